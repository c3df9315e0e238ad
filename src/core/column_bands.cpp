#include "core/column_bands.h"

#include "core/column_bands_detail.h"

#include "core/bernstein.h"
#include "core/deep_bands.h"
#include "core/frustum_form.h"
#include "core/simd_clones.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>

namespace sc {
namespace {

using column_detail::Band;
using column_detail::laneStride;

// G restricted to [v0, v1] in v, transposed so that j runs fastest (the w restriction's lanes);
// and from `extended` too, where given.
Band restrictInV(const std::vector<double>& g, const std::vector<DoubleDouble>* extended, int n, int first, int last,
                 int height) {
  Band band;
  band.first = first;
  band.last = last;
  const double v0 = static_cast<double>(first) / height, v1 = static_cast<double>(last + 1) / height;
  band.split = v0;
  const int lanes = laneStride(n);
  std::vector<double> gi(static_cast<std::size_t>(n) * n);
  band.g.assign(static_cast<std::size_t>(n) * n * lanes, 0.0);
  for (int i = 0; i < n; ++i) {
    std::copy_n(g.begin() + static_cast<std::ptrdiff_t>(i) * n * n, n * n, gi.begin());
    band.v0 = restrictBernstein(gi.data(), n, n, n, v0, v1); // index j at stride n, lanes k
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        band.g[(static_cast<std::size_t>(i) * n + k) * lanes + j] = gi[static_cast<std::size_t>(j) * n + k];
  }
  band.v1 = v1;
  if (!extended) return band;
  DoubleDoubles ge;
  ge.assign(static_cast<std::size_t>(n) * n);
  band.gExtended.assign(static_cast<std::size_t>(n) * n * lanes);
  for (int i = 0; i < n; ++i) {
    for (std::size_t jk = 0; jk < ge.size(); ++jk) ge.set(jk, (*extended)[static_cast<std::size_t>(i) * n * n + jk]);
    restrictExtended(ge, n, n, n, v0, v1);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        band.gExtended.set((static_cast<std::size_t>(i) * n + k) * lanes + j, ge[static_cast<std::size_t>(j) * n + k]);
  }
  return band;
}

// The union of the clip intervals of each column's rays in rows first..last, into
// windows[0 .. width): empty where none meets the clip volume. Row by row, so that the clip
// intervals are read in order: column by column, each row's read was a cache line of its own
// (a stride of the image's width).
void bandWindows(const std::vector<float>& clip, int width, int first, int last, Interval* windows) {
  std::vector<double> lo(static_cast<std::size_t>(width), 2.0), hi(static_cast<std::size_t>(width), -1.0);
  for (int q = first; q <= last; ++q) {
    const float* row = clip.data() + 2 * static_cast<std::size_t>(q) * width;
    for (int p = 0; p < width; ++p) {
      const float a = row[2 * p], b = row[2 * p + 1];
      if (!(a < b)) continue;
      lo[static_cast<std::size_t>(p)] = std::min<double>(lo[static_cast<std::size_t>(p)], a);
      hi[static_cast<std::size_t>(p)] = std::max<double>(hi[static_cast<std::size_t>(p)], b);
    }
  }
  for (int p = 0; p < width; ++p) {
    const double a = lo[static_cast<std::size_t>(p)], b = hi[static_cast<std::size_t>(p)];
    windows[p] = a < b ? Interval{a, b} : Interval{};
  }
}

// to_l <- w to_l + v from_l over one row of lanes (the same doubles as v from_l + w to_l: IEEE
// addition commutes); restrict, so that the compiler vectorizes it without runtime overlap checks.
[[gnu::always_inline]] inline void lerpRow(double* __restrict to, const double* __restrict from, int count, double w,
                                           double v) {
  for (int l = 0; l < count; ++l) to[l] = w * to[l] + v * from[l];
}

} // namespace

SC_SIMD_CLONES double restrictBernstein(double* x, int n, int s, int count, double a, double b) {
  const int d = n - 1;
  if (b < 1.0) { // the left part of the split at b: x_k <- (1 − b) x_{k−1} + b x_k, from the top
    const double o = 1.0 - b;
    for (int r = 1; r <= d; ++r)
      for (int k = d; k >= r; --k) {
        double* to = x + static_cast<std::ptrdiff_t>(k) * s;
        lerpRow(to, to - s, count, b, o);
      }
  }
  if (!(a > 0.0)) return 0.0;
  const double t = a / b, o = 1.0 - t; // the right part of [0, b] split at a / b
  for (int r = 1; r <= d; ++r)
    for (int k = 0; k <= d - r; ++k) {
      double* to = x + static_cast<std::ptrdiff_t>(k) * s;
      lerpRow(to, to + s, count, o, t);
    }
  return t * b;
}

SC_SIMD_CLONES void splitBernstein(double* x, double* left, int n, int s, int count, double t) {
  const int d = n - 1;
  const double o = 1.0 - t;
  std::copy_n(x, count, left);
  for (int r = 1; r <= d; ++r) { // in place: x_k <- o x_k + t x_{k+1}, so x ends as the right part
    for (int k = 0; k <= d - r; ++k) {
      double* to = x + static_cast<std::ptrdiff_t>(k) * s;
      lerpRow(to, to + s, count, o, t);
    }
    std::copy_n(x, count, left + static_cast<std::ptrdiff_t>(r) * s); // the left part's coefficient r
  }
}

std::vector<double> absoluteValues(const std::vector<double>& g) {
  std::vector<double> out(g.size());
  std::transform(g.begin(), g.end(), out.begin(), [](double v) { return std::fabs(v); });
  return out;
}

double ColumnBands::stageUnit(double stageError) const { return (15.0 * degree + 3.0) * 0x1p-53 + stageError; }

BoundUnits bandBoundUnits(int degree, double unit, double stageError) {
  return {(degree + 4.0) * unit * (1.0 + 1e-5), ((15.0 * degree + 3.0) * 0x1p-53 + stageError) * (1.0 + 1e-5)};
}

DeepSearchBound deepSearchBound(int degree, double stageError, double scale) {
  return {((18.0 * degree + 3.0) * 0x1p-53 + stageError) * scale, 3.0 * degree * 0x1p-53 * scale};
}

double extendedStageUnit(int degree, double stageError) { return (18.0 * degree + 3.0) * 0x1p-100 + stageError; }

DeepSearchBound extendedSearchBound(int degree, double stageError, double scale) {
  return {extendedStageUnit(degree, stageError) * scale, 3.0 * degree * 0x1p-100 * scale};
}

double bandLeafWidth(const FrustumMap& map, int height, int bandRows) {
  const double pixel = (map.nearHalfHeight() + map.farHalfHeight()) / height; // at the middle depth
  return 0.25 * bandRows * pixel / (map.farDistance() - map.nearDistance());
}

BandHalves bandHalves(const Interval& whole) {
  BandHalves h;
  h.middle = static_cast<float>(0.5 * (whole.lo + whole.hi));
  h.split = whole.lo < h.middle && h.middle < whole.hi;
  h.at = h.split ? (h.middle - whole.lo) / (whole.hi - whole.lo) : 0.0;
  return h;
}

bool halvesInDoubleDouble(int degree) { return degree >= kHalvesInDoubleDoubleFrom; }

int defaultColumnBands(int height) { return std::clamp(height / 32, 1, 4); }

void computeColumnBands(const std::vector<double>& g, int degree, const std::vector<float>& clip, int width, int height,
                        int bands, int threads, ColumnBands& out, const BandDepthSearch& search) {
  const int d = degree, n = d + 1, kp = (n + 3) / 4;
  out.width = width;
  out.height = height;
  out.degree = d;
  out.bandRows = bandRowsOf(height, bands);
  out.bands = (height + out.bandRows - 1) / out.bandRows;
  out.texelsPerRow = kp;
  out.tPrime.assign(static_cast<std::size_t>(width) * n * kp * 4, 0.0f);
  out.basis.assign(static_cast<std::size_t>(height) * n * 4, 0.0f);

  const auto rowsOf = [&](int b) {
    const int first = b * out.bandRows;
    return std::pair{first, std::min(height, first + out.bandRows) - 1};
  };
  std::vector<Interval> windows(static_cast<std::size_t>(out.bands) * width);
  for (int b = 0; b < out.bands; ++b) {
    const auto [first, last] = rowsOf(b);
    bandWindows(clip, width, first, last, windows.data() + static_cast<std::size_t>(b) * width);
  }
  // The deep layout where some band's pieces are under kDeepPiece of its window (bandsOfColumns
  // searches those), so that the default views upload no more than their three windows; and
  // only then, or from kHalvesInDoubleDoubleFrom, G restricted in v in double-double (the deep
  // bands' windows take it, and there every band's).
  const bool mayBeDeep = search.leafWidth > 0.0 && std::isfinite(search.stageError) &&
                         std::any_of(windows.begin(), windows.end(), [&](const Interval& w) {
                           return w.lo < w.hi && search.leafWidth / (w.hi - w.lo) < kDeepPiece;
                         });

  std::vector<Band> rowBands;
  std::vector<double> value(static_cast<std::size_t>(n)), slope(static_cast<std::size_t>(n));
  for (int b = 0; b < out.bands; ++b) {
    const auto [first, last] = rowsOf(b);
    rowBands.push_back(
        restrictInV(g, mayBeDeep || halvesInDoubleDouble(d) ? search.extended : nullptr, n, first, last, height));
    const Band& band = rowBands.back();
    const double length = band.v1 - band.v0;
    for (int q = first; q <= last; ++q) {
      const double local = ((q + 0.5) / height - band.v0) / length;
      bernsteinBasis(d, local, value.data());
      bernsteinDerivativeBasis(d, local, slope.data());
      for (int j = 0; j < n; ++j) {
        float* texel = out.basis.data() + (static_cast<std::size_t>(q) * n + j) * 4;
        texel[0] = static_cast<float>(value[static_cast<std::size_t>(j)]);
        texel[2] = static_cast<float>(slope[static_cast<std::size_t>(j)] / length);
      }
    }
  }
  out.windowsPerBand = mayBeDeep ? kDeepBandWindows : kBandWindows;
  const std::size_t columns = static_cast<std::size_t>(out.bands) * out.windowsPerBand * width;
  // T is written where a window is used, its padding included, and read nowhere else (root.frag
  // skips an empty window): not filled first, which was megabytes of stores a frame.
  out.t.resize(columns * n * kp * 4);
  out.scale.assign(columns * kp * 4, 0.0f);
  out.window.assign(columns * 4, 0.0f);
  if (mayBeDeep) {
    out.tPrimeBands.resize(out.t.size());
    out.tVBands.resize(out.t.size());
  }
  std::atomic<int> deepBands{0};
  const column_detail::Columns job{d,        width,           search, g,  absoluteValues(g), rowBands,
                                   makePixelBasis(width, d), std::move(windows), clip, out, deepBands};
  std::atomic<int> next{0};
  const auto run = [&job, &next] { column_detail::bandsOfColumns(job, next); };
  std::vector<std::thread> pool;
  threads = std::clamp(threads, 1, (width + column_detail::kColumnsPerTake - 1) / column_detail::kColumnsPerTake);
  for (int i = 1; i < threads; ++i) pool.emplace_back(run);
  run();
  for (std::thread& th : pool) th.join();
  out.deepBands = deepBands.load();
}

} // namespace sc
