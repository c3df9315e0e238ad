#include "core/image_compare.h"

#include <algorithm>
#include <cmath>

namespace sc {

CompareResult compareImages(const Image& a, const Image& b, const CompareOptions& o) {
  CompareResult r;
  r.sizesMatch = a.width == b.width && a.height == b.height;
  if (!r.sizesMatch) return r;
  const int channels = std::min(a.channels, b.channels);
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      double pixelMax = 0.0;
      for (int c = 0; c < channels; ++c) {
        const double d = std::fabs(static_cast<double>(a.at(x, y)[c]) - b.at(x, y)[c]);
        pixelMax = std::max(pixelMax, d);
        sum += d;
      }
      if (pixelMax > r.maxDifference) {
        r.maxDifference = pixelMax;
        r.worstX = x;
        r.worstY = y;
      }
      r.failing += pixelMax > o.fail;
    }
  const double pixels = static_cast<double>(a.width) * a.height;
  r.meanDifference = pixels > 0 ? sum / (pixels * channels) : 0.0;
  r.failingPercent = pixels > 0 ? 100.0 * static_cast<double>(r.failing) / pixels : 0.0;
  r.passed = r.failingPercent <= o.failPercent && !(r.maxDifference > o.hardFail);
  return r;
}

Image differenceImage(const Image& a, const Image& b, float gain) {
  Image d(a.width, a.height, 4);
  if (a.width != b.width || a.height != b.height) return d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      float* o = d.at(x, y);
      for (int c = 0; c < 3; ++c) o[c] = std::min(1.0f, gain * std::fabs(a.at(x, y)[c] - b.at(x, y)[c]));
      o[3] = 1.0f;
    }
  return d;
}

} // namespace sc
