#include "core/tile_ranges.h"

#include "core/bernstein.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sc {
namespace {

constexpr double kUnit = 0x1p-53;
constexpr int kClipRounds = 2;         // Bézier clipping rounds in w after the first hull
constexpr double kWidening = 1e-12;    // of each computed crossing (its rounding is ~1e-15)
constexpr double kWorthClipping = 0.9; // a round that keeps more than this of [0, 1] stops

using Box = std::vector<double>; // g_ijk at (i n + j) n + k

// One de Casteljau split of the n values at line[0], line[stride], ... at t: left on [0, t],
// right on [t, 1] (same layout). scratch holds n values.
void splitLine(const double* line, std::size_t stride, int n, double t, double* scratch, double* left, double* right) {
  const int d = n - 1;
  const double s = 1.0 - t;
  for (int i = 0; i < n; ++i) scratch[i] = line[static_cast<std::size_t>(i) * stride];
  left[0] = scratch[0];
  right[static_cast<std::size_t>(d) * stride] = scratch[d];
  for (int level = 1; level <= d; ++level) {
    for (int i = 0; i <= d - level; ++i) scratch[i] = s * scratch[i] + t * scratch[i + 1];
    left[static_cast<std::size_t>(level) * stride] = scratch[0];
    right[static_cast<std::size_t>(d - level) * stride] = scratch[d - level];
  }
}

// Splits box along axis (0: u = i, 1: v = j) at t into left and right.
void splitAxis(const Box& box, int n, int axis, double t, Box& left, Box& right) {
  left.resize(box.size());
  right.resize(box.size());
  const std::size_t nn = static_cast<std::size_t>(n);
  const std::size_t stride = axis == 0 ? nn * nn : nn;
  std::array<double, kMaxBernsteinDegree + 1> scratch;
  // Lines along the axis start where its index is 0: (0, j, k) for u, (i, 0, k) for v.
  for (std::size_t outer = 0; outer < nn; ++outer)
    for (std::size_t k = 0; k < nn; ++k) {
      const std::size_t start = axis == 0 ? outer * nn + k : outer * nn * nn + k;
      splitLine(box.data() + start, stride, n, t, scratch.data(), left.data() + start, right.data() + start);
    }
}

// box restricted in w to [a, b] (in place): two splits of each row of k.
void restrictW(Box& box, int n, double a, double b) {
  std::array<double, kMaxBernsteinDegree + 1> scratch, unused;
  for (std::size_t row = 0; row < box.size(); row += static_cast<std::size_t>(n)) {
    double* c = box.data() + row;
    if (b < 1.0) splitLine(c, 1, n, b, scratch.data(), c, unused.data());     // c on [0, b]
    if (a > 0.0) splitLine(c, 1, n, a / b, scratch.data(), unused.data(), c); // c on [a, b]
  }
}

// H ∩ {y = 0} for the hull H of (k/d, min_ij g_ijk - e) and (k/d, max_ij g_ijk + e).
TileRange hullRange(const Box& box, int n, double e) {
  const int d = n - 1;
  std::array<double, kMaxBernsteinDegree + 1> lo{}, hi{};
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t row = 0; row < box.size(); row += static_cast<std::size_t>(n))
    for (int k = 0; k < n; ++k) {
      const double g = box[row + static_cast<std::size_t>(k)];
      lo[static_cast<std::size_t>(k)] = std::min(lo[static_cast<std::size_t>(k)], g);
      hi[static_cast<std::size_t>(k)] = std::max(hi[static_cast<std::size_t>(k)], g);
    }
  for (int k = 0; k < n; ++k) {
    lo[static_cast<std::size_t>(k)] -= e;
    hi[static_cast<std::size_t>(k)] += e;
  }
  TileRange r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  const auto x = [d](int k) { return d > 0 ? static_cast<double>(k) / d : 0.0; };
  // Every point at or below 0 against every point at or above it: the hull's edges are among
  // these segments (either end may be a min or a max).
  for (int a = 0; a < 2 * n; ++a) {
    const double below = (a % 2 ? hi : lo)[static_cast<std::size_t>(a / 2)];
    if (!(below <= 0.0)) continue;
    for (int b = 0; b < 2 * n; ++b) {
      const double above = (b % 2 ? hi : lo)[static_cast<std::size_t>(b / 2)];
      if (!(above >= 0.0)) continue;
      // The segment from (x_a, below) to (x_b, above) crosses 0 here.
      const double span = above - below;
      const double at = span > 0.0 ? x(a / 2) + (x(b / 2) - x(a / 2)) * (-below / span) : x(a / 2);
      r.lo = std::min(r.lo, at);
      r.hi = std::max(r.hi, at);
    }
  }
  if (r.empty()) return TileRange{};
  r.lo = std::max(0.0, r.lo - kWidening);
  r.hi = std::min(1.0, r.hi + kWidening);
  return r;
}

struct TreeContext {
  int n = 0, tileSize = 0;
  double margin = 0.0; // e: bound on |computed - exact| of every sub-box coefficient
  TileRanges* out = nullptr;
};

// The leaf's range: the hull, then Bézier clipping rounds in w. `box` covers the domain
// [lo, hi] of w; each round restricts it to the hull's part of that domain.
TileRange leafRange(const TreeContext& ctx, Box box) {
  TileRange inner = hullRange(box, ctx.n, ctx.margin);
  TileRange r = inner;
  double lo = 0.0, hi = 1.0;
  for (int round = 0; round < kClipRounds && !inner.empty() && inner.hi - inner.lo < kWorthClipping; ++round) {
    restrictW(box, ctx.n, inner.lo, inner.hi);
    const double length = hi - lo;
    hi = lo + length * inner.hi;
    lo = lo + length * inner.lo;
    inner = hullRange(box, ctx.n, ctx.margin);
    if (inner.empty()) return inner;
    r = TileRange{std::max(0.0, lo + (hi - lo) * inner.lo - kWidening),
                  std::min(1.0, lo + (hi - lo) * inner.hi + kWidening)};
  }
  return r;
}

// The node's pixels [x0, x1) x [y0, y1) with its sub-box coefficients.
void visit(const TreeContext& ctx, int x0, int x1, int y0, int y1, const Box& box) {
  ++ctx.out->nodes;
  const int ts = ctx.tileSize;
  const int tilesX = (x1 - x0 + ts - 1) / ts, tilesY = (y1 - y0 + ts - 1) / ts;
  if (tilesX == 1 && tilesY == 1) {
    ctx.out->range[static_cast<std::size_t>((y0 / ts) * ctx.out->columns + x0 / ts)] = leafRange(ctx, box);
    return;
  }
  if (hullRange(box, ctx.n, ctx.margin).empty()) return; // the tiles keep their empty ranges
  Box left, right;
  if (tilesX >= tilesY) {
    const int xm = x0 + (tilesX + 1) / 2 * ts;
    splitAxis(box, ctx.n, 0, static_cast<double>(xm - x0) / (x1 - x0), left, right);
    visit(ctx, x0, xm, y0, y1, left);
    visit(ctx, xm, x1, y0, y1, right);
  } else {
    const int ym = y0 + (tilesY + 1) / 2 * ts;
    splitAxis(box, ctx.n, 1, static_cast<double>(ym - y0) / (y1 - y0), left, right);
    visit(ctx, x0, x1, y0, ym, left);
    visit(ctx, x0, x1, ym, y1, right);
  }
}

} // namespace

double TileRanges::emptyFraction() const {
  if (range.empty()) return 0.0;
  long long empty = 0;
  for (const TileRange& r : range) empty += r.empty();
  return static_cast<double>(empty) / static_cast<double>(range.size());
}

int defaultTileSize(int degree) {
  if (degree <= 4) return 16;
  if (degree <= 8) return 32;
  if (degree <= 16) return 64;
  return 128;
}

double tileRangeError(const FrustumForm& form) {
  const double measured = form.stageError();
  return std::isfinite(measured) ? measured : 16.0 * form.estimatedRelativeError();
}

TileRanges computeTileRanges(const FrustumForm& form, int width, int height, int tileSize, double relativeError) {
  TileRanges out;
  out.tileSize = std::max(1, tileSize);
  out.columns = (width + out.tileSize - 1) / out.tileSize;
  out.rows = (height + out.tileSize - 1) / out.tileSize;
  out.range.assign(static_cast<std::size_t>(out.columns) * out.rows, TileRange{});
  const int n = form.size();
  const Box& g = form.coefficients();
  double maxAbs = 0.0;
  for (double v : g) maxAbs = std::max(maxAbs, std::fabs(v));
  // Splits a coefficient goes through: one per tree level in u or v (a level halves the tiles
  // across or down), and two per clipping round in w.
  int levels = 0;
  for (int t = 1; t < out.columns; t *= 2) ++levels;
  for (int t = 1; t < out.rows; t *= 2) ++levels;
  const int splits = levels + 2 * kClipRounds;
  TreeContext ctx;
  ctx.n = n;
  ctx.tileSize = out.tileSize;
  ctx.margin = (relativeError + 4.0 * n * kUnit * splits) * maxAbs * (1.0 + 1e-9);
  ctx.out = &out;
  if (!std::isfinite(ctx.margin)) {
    for (TileRange& r : out.range) r = TileRange{0.0, 1.0};
    return out;
  }
  visit(ctx, 0, width, 0, height, g);
  return out;
}

} // namespace sc
