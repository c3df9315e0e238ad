#include "core/dither.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sc {
namespace {

struct Tap {
  int dx, dy;
  double weight;
};

// The error-diffusion kernels, weights summing to 1, for a left-to-right pass.
std::vector<Tap> kernel(int method) {
  if (method == 0) return {{1, 0, 7 / 16.0}, {-1, 1, 3 / 16.0}, {0, 1, 5 / 16.0}, {1, 1, 1 / 16.0}};
  const double jjn[3][5] = {{0, 0, 0, 7, 5}, {3, 5, 7, 5, 3}, {1, 3, 5, 3, 1}};
  const double stucki[3][5] = {{0, 0, 0, 8, 4}, {2, 4, 8, 4, 2}, {1, 2, 4, 2, 1}};
  const auto& w = method == 1 ? jjn : stucki;
  const double sum = method == 1 ? 48.0 : 42.0;
  std::vector<Tap> taps;
  for (int dy = 0; dy < 3; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      if (w[dy][dx + 2] > 0) taps.push_back({dx, dy, w[dy][dx + 2] / sum});
  return taps;
}

Bilevel diffused(std::vector<double> g, int width, int height, int method, bool serpentine) {
  Bilevel out{width, height, std::vector<std::uint8_t>(g.size(), 1)};
  const std::vector<Tap> taps = kernel(method);
  for (int y = 0; y < height; ++y) {
    const bool back = serpentine && (y & 1);
    for (int i = 0; i < width; ++i) {
      const int x = back ? width - 1 - i : i;
      const std::size_t at = static_cast<std::size_t>(y) * width + x;
      const double v = g[at], chosen = v >= 0.5 ? 1.0 : 0.0;
      out.white[at] = static_cast<std::uint8_t>(chosen);
      const double error = v - chosen;
      for (const Tap& t : taps) {
        const int nx = x + (back ? -t.dx : t.dx), ny = y + t.dy;
        if (nx >= 0 && nx < width && ny < height) g[static_cast<std::size_t>(ny) * width + nx] += error * t.weight;
      }
    }
  }
  return out;
}

// Bayer's matrix of side n (a power of two), thresholds in (0, 1).
double bayer(int n, int x, int y) {
  int v = 0;
  for (int bit = 1; bit < n; bit *= 2) { // the lowest bits weigh most: neighbours far apart in order
    const int xb = (x & bit) ? 1 : 0, yb = (y & bit) ? 1 : 0;
    v = 4 * v + (((xb ^ yb) << 1) | yb); // [[0, 2], [3, 1]] at each scale
  }
  return (v + 0.5) / (n * n);
}

Bilevel ordered(const std::vector<double>& g, int width, int height, int method, int patternSize) {
  static const int kCluster[4][4] = {{12, 5, 6, 13}, {4, 0, 1, 7}, {11, 3, 2, 8}, {15, 10, 9, 14}};
  const int n = 4 << std::clamp(patternSize, 0, 2);
  Bilevel out{width, height, std::vector<std::uint8_t>(g.size(), 1)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double threshold = method == 3 ? (kCluster[y % 4][x % 4] + 0.5) / 16.0 : bayer(n, x % n, y % n);
      const std::size_t at = static_cast<std::size_t>(y) * width + x;
      out.white[at] = g[at] >= threshold ? 1 : 0;
    }
  return out;
}

} // namespace

Bilevel dither(const Image& picture, const DitherOptions& o) {
  if (o.method < 0 || o.method > 4)
    throw std::invalid_argument("dithering_method " + std::to_string(o.method) +
                                ": surfcast dithers with 0-4 (Floyd-Steinberg, Jarvis-Judice-Ninke, Stucki, clustered "
                                "dot, dispersed dot), not dot diffusion");
  std::vector<double> g(static_cast<std::size_t>(picture.width) * picture.height);
  const double exponent = o.gamma > 0 ? 1.0 / o.gamma : 1.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const float* p = picture.pixels.data() + i * static_cast<std::size_t>(picture.channels);
    const double y = picture.channels >= 3 ? 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2] : p[0];
    g[i] = std::pow(std::clamp(y, 0.0, 1.0), exponent);
    bool background = o.background >= 0.0 && picture.channels >= 3;
    for (int c = 0; c < 3 && background; ++c) background = std::fabs(p[c] - o.backgroundColor[c]) < 1.0f / 512;
    if (background) g[i] = std::min(o.background, 1.0);
  }
  return o.method <= 2 ? diffused(std::move(g), picture.width, picture.height, o.method, o.serpentine)
                       : ordered(g, picture.width, picture.height, o.method, o.patternSize);
}

} // namespace sc
