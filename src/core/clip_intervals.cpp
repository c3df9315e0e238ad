// Every pixel's clip interval in double, for the certified programs and the CPU renderer's rays
// (core/column_bands.h, computeClipIntervals and clipIntervalsOfRow).
#include "core/column_bands.h"
#include "core/simd_clones.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <thread>

namespace sc {

// For a clip sphere, FrustumMap::clipInterval's arithmetic in the same order (so the same
// doubles), branch-free over the row so that it runs over SIMD lanes; else the call per pixel.
SC_SIMD_CLONES void clipIntervalsOfRow(const FrustumMap& map, int width, int height, int q, Interval* out) {
  const ClipVolume& clip = map.clip();
  if (clip.shape != ClipShape::Sphere) {
    for (int p = 0; p < width; ++p) out[p] = map.clipInterval((p + 0.5) / width, (q + 0.5) / height);
    return;
  }
  const glm::dvec3 e = map.eye(), f = map.forward(), r = map.right(), up = map.up(), c = clip.center;
  const glm::dvec3 nearBase = e + map.nearDistance() * f, farBase = e + map.farDistance() * f;
  const double nw = map.nearHalfWidth(), nh = map.nearHalfHeight(), fw = map.farHalfWidth(), fh = map.farHalfHeight();
  const double r2 = clip.radius * clip.radius;
  const double v = (q + 0.5) / height;
  const glm::dvec3 nearUp = (1.0 - 2.0 * v) * nh * up, farUp = (1.0 - 2.0 * v) * fh * up;
  for (int p = 0; p < width; ++p) {
    const double s = 2.0 * ((p + 0.5) / width) - 1.0, sn = s * nw, sf = s * fw;
    double a = 0.0, b = 0.0, k = 0.0;
    for (int x = 0; x < 3; ++x) { // glm::dot's order: x, y, z
      const double pn = nearBase[x] + sn * r[x] + nearUp[x], pf = farBase[x] + sf * r[x] + farUp[x];
      const double d = pf - pn, pc = pn - c[x];
      a += d * d;
      b += d * pc;
      k += pc * pc;
    }
    b *= 2.0;
    k -= r2;
    const double disc = b * b - 4.0 * a * k;
    const double h = -0.5 * (b + std::copysign(std::sqrt(std::max(disc, 0.0)), b));
    const double r0 = h / a, r1 = k / (h != 0.0 ? h : a); // h = 0: r0 = 0 = k / a
    const double lo = std::max(std::min(r0, r1), 0.0), hi = std::min(std::max(r0, r1), 1.0);
    const bool miss = (disc < 0.0) | (a == 0.0) | !(lo <= hi); // | : no branches
    out[p].lo = miss ? 0.0 : lo; // a miss: Interval{}, as clipInterval returns
    out[p].hi = miss ? -1.0 : hi;
  }
}

namespace {

// Rows first..last of computeClipIntervals.
void clipIntervalsOfRows(const FrustumMap& map, int width, int height, int first, int last, float* out) {
  std::vector<Interval> row(static_cast<std::size_t>(width));
  for (int q = first; q <= last; ++q) {
    clipIntervalsOfRow(map, width, height, q, row.data());
    float* to = out + 2 * static_cast<std::size_t>(q) * width;
    for (int p = 0; p < width; ++p) {
      const Interval& w = row[static_cast<std::size_t>(p)];
      to[2 * p] = w.empty() ? 2.0f : static_cast<float>(w.lo);
      to[2 * p + 1] = w.empty() ? -1.0f : static_cast<float>(w.hi);
    }
  }
}

} // namespace

void computeClipIntervals(const FrustumMap& map, int width, int height, std::vector<float>& out) {
  out.resize(2 * static_cast<std::size_t>(width) * height);
  const int threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, std::min(8, height));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i)
    pool.emplace_back(clipIntervalsOfRows, std::cref(map), width, height, height * i / threads,
                      height * (i + 1) / threads - 1, out.data());
  clipIntervalsOfRows(map, width, height, 0, height / threads - 1, out.data());
  for (std::thread& th : pool) th.join();
}

} // namespace sc
