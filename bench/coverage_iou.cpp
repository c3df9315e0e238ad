// bench/coverage_iou A.png B.png R,G,B: how well two pictures of a surface agree in what they
// cover, as bench/jsurf-compare uses it against jsurf. The coverage of an image is the set of
// pixels that differ from the background colour R,G,B (0..1) by more than 0.06 in some channel
// (anti-aliased rims and JPEG-free PNGs both stay well clear of it). Prints one line:
//   iou I  a A  b B  both N  mean-color-difference M
// I = |A ∩ B| / |A ∪ B|, M = the mean over the shared coverage of the largest channel
// difference. Exit 0, or 3 when an image cannot be read or the sizes differ.
#include "io/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: coverage_iou A.png B.png R,G,B\n");
    return 2;
  }
  double bg[3] = {0, 0, 0};
  std::istringstream in(argv[3]);
  char comma = 0;
  if (!(in >> bg[0] >> comma >> bg[1] >> comma >> bg[2])) {
    std::fprintf(stderr, "coverage_iou: background '%s': expected R,G,B in 0..1\n", argv[3]);
    return 2;
  }
  try {
    const sc::Image a = sc::io::readImage(argv[1]), b = sc::io::readImage(argv[2]);
    if (a.width != b.width || a.height != b.height) {
      std::fprintf(stderr, "coverage_iou: sizes differ: %dx%d and %dx%d\n", a.width, a.height, b.width, b.height);
      return 3;
    }
    const auto covered = [&](const sc::Image& im, int x, int y) {
      const float* p = im.at(x, y);
      for (int c = 0; c < 3; ++c)
        if (std::fabs(p[c] - bg[c]) > 0.06) return true;
      return false;
    };
    long long inA = 0, inB = 0, both = 0;
    double colour = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        const bool ca = covered(a, x, y), cb = covered(b, x, y);
        inA += ca;
        inB += cb;
        if (!(ca && cb)) continue;
        ++both;
        double d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, static_cast<double>(std::fabs(a.at(x, y)[c] - b.at(x, y)[c])));
        colour += d;
      }
    const long long either = inA + inB - both;
    std::printf("iou %.4f  a %lld  b %lld  both %lld  mean-color-difference %.4f\n",
                either ? static_cast<double>(both) / static_cast<double>(either) : 1.0, inA, inB, both,
                both ? colour / static_cast<double>(both) : 0.0);
  } catch (const sc::io::IoError& e) {
    std::fprintf(stderr, "coverage_iou: %s\n", e.what());
    return 3;
  }
  return 0;
}
