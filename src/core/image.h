// An RGBA float image and the per-pixel outputs (AOVs) of a render.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace sc {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 4;
  std::vector<float> pixels; // row-major from the top row, interleaved channels

  Image() = default;
  Image(int w, int h, int c = 4)
      : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, 0.0f) {}
  float* at(int x, int y) { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
  const float* at(int x, int y) const { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
};

// Per pixel, in double so tests can compare renderers at full precision; NaN where the ray
// misses. position and normal hold 3 values per pixel.
struct SurfaceBuffers {
  int width = 0;
  int height = 0;
  std::vector<double> depth;    // distance along the ray from its origin (eye, or eye plane)
  std::vector<double> position; // world-space hit point
  std::vector<double> normal;   // world-space unit normal (∇f / |∇f|, facing the viewer)
  // All crossings (RenderRequest::rootLayers): per pixel `layers` entries, k-th crossing's
  // distance along the ray (as depth) and its surface's index in scene order; NaN past the last.
  int layers = 0;
  std::vector<double> layerDepth;
  std::vector<double> layerSurface;

  void resize(int w, int h, int crossings = 0) {
    width = w;
    height = h;
    layers = crossings;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    depth.assign(n, nan);
    position.assign(3 * n, nan);
    normal.assign(3 * n, nan);
    layerDepth.assign(n * static_cast<std::size_t>(crossings), nan);
    layerSurface.assign(n * static_cast<std::size_t>(crossings), nan);
  }
  bool hit(int x, int y) const { return !std::isnan(depth[static_cast<std::size_t>(y) * width + x]); }
};

} // namespace sc
