#include "core/deep_bands.h"

#include "core/column_bands.h"
#include "core/simd_clones.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sc {
namespace {

// The run spans at most this many pieces from its first (the left half's end): within it the
// first roots of a band's rays are one cluster (a cone's two sheets at a node, with the pieces
// between them that hold no root of any ray of the band); past it they are not, and the search
// would cost more than the rays. With 32, at 10^7 the cluster outgrew the run (the first roots
// just past it, in the right half at the far end's scale), and a quarter of the rays went to the
// CPU.
constexpr int kRunPieces = 128;

// Whether every coefficient of the bivariate x (index k at stride s, lanes j < n) has one sign
// beyond e: then neither x nor any polynomial within e of it has a zero on its box. A
// double-double's value is compared as its double, less 2^-51 of it (more than its rounding).
inline double valueBelow(double v) { return v; }
inline double valueBelow(const DoubleDouble& v) {
  const double x = static_cast<double>(v);
  return x - 0x1p-51 * std::fabs(x);
}
inline double valueAbove(double v) { return v; }
inline double valueAbove(const DoubleDouble& v) {
  const double x = static_cast<double>(v);
  return x + 0x1p-51 * std::fabs(x);
}
template <typename Real> bool oneSign(const Real* x, int n, int s, double e) {
  bool positive = true, negative = true;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const Real& v = x[static_cast<std::ptrdiff_t>(k) * s + j];
      positive = positive && valueBelow(v) > e;
      negative = negative && valueAbove(v) < -e;
    }
  return positive || negative;
}

// a + b with the low parts summed in double (Dekker's sum, QD's "sloppy" add): within
// 2^-104 (|a| + |b|) rather than of |a + b|, which is all a convex combination's bound asks, in
// half the operations of operator+.
inline DoubleDouble sumOf(const DoubleDouble& a, const DoubleDouble& b) {
  const DoubleDouble s = dd::twoSum(a.hi, b.hi);
  return dd::quickTwoSum(s.hi, s.lo + (a.lo + b.lo));
}

// x becomes its part on [1/2, 1], `left` the part on [0, 1/2] (splitBernstein's layout at t =
// 1/2): in double-double each level is a sum (sumOf) halved (exact), within 2^-104 of |a| + |b|
// over 2.
void splitInHalf(double* x, double* left, int n, int lanes) { splitBernstein(x, left, n, lanes, lanes, 0.5); }
void splitInHalf(DoubleDouble* x, DoubleDouble* left, int n, int lanes) {
  const int d = n - 1;
  std::copy_n(x, lanes, left);
  for (int r = 1; r <= d; ++r) {
    for (int k = 0; k <= d - r; ++k) {
      DoubleDouble* to = x + static_cast<std::ptrdiff_t>(k) * lanes;
      for (int l = 0; l < lanes; ++l) {
        const DoubleDouble sum = sumOf(to[l], to[l + lanes]);
        to[l] = {0.5 * sum.hi, 0.5 * sum.lo};
      }
    }
    std::copy_n(x, lanes, left + static_cast<std::ptrdiff_t>(r) * lanes);
  }
}

template <typename Real>
FirstRun firstRunOf(const Real* x, int n, int lanes, double e0, double de, double piece, std::vector<Real>& stack) {
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const int maxDepth = std::clamp(static_cast<int>(std::ceil(-std::log2(piece))), 1, 60);
  stack.resize(nl * (maxDepth + 2));
  std::copy_n(x, nl, stack.begin());
  struct Node {
    double lo, hi;
    int depth;
  };
  std::vector<Node> nodes{{0.0, 1.0, 0}}; // nodes[i]'s coefficients at stack[i nl]
  FirstRun run;
  double limit = 2.0; // a + kRunPieces pieces, once a is found
  while (!nodes.empty()) {
    const Node node = nodes.back();
    if (node.lo >= limit) {
      run.full = run.b >= limit;
      return run;
    }
    Real* here = stack.data() + (nodes.size() - 1) * nl;
    if (oneSign(here, n, lanes, e0 + de * node.depth)) {
      nodes.pop_back();
      continue;
    }
    if (node.depth >= maxDepth) {
      if (!run.found) {
        run.a = node.lo;
        limit = node.lo + kRunPieces * (node.hi - node.lo);
      }
      run.found = true;
      run.b = node.hi;
      nodes.pop_back();
      continue;
    }
    // here becomes the right half, the left goes on top: the next popped.
    const double middle = 0.5 * (node.lo + node.hi);
    splitInHalf(here, here + nl, n, lanes);
    nodes.back() = {middle, node.hi, node.depth + 1};
    nodes.push_back({node.lo, middle, node.depth + 1});
  }
  return run;
}

} // namespace

FirstRun firstRun(const double* x, int n, int lanes, double e0, double de, double piece, std::vector<double>& stack) {
  return firstRunOf(x, n, lanes, e0, de, piece, stack);
}

FirstRun firstRun(const DoubleDouble* x, int n, int lanes, double e0, double de, double piece,
                  std::vector<DoubleDouble>& stack) {
  return firstRunOf(x, n, lanes, e0, de, piece, stack);
}

namespace {

// The growth of the windows past a run, at most: over a window g times longer than its
// distance from the node, f near a node grows by ~g^2 and a sheet's values by more; 16 keeps
// that within float's reach (docs/benchmarks.md, "Behind the code", has what was measured).
constexpr double kWindowGrowth = 16.0;

// `count` windows from `from` to `to` whose lengths grow by one factor from `first`, the last
// ending at `to` (equal lengths where count of `first` would reach past it), into out.
void geometricWindows(float from, double first, float to, int count, Interval* out) {
  const double rest = static_cast<double>(to) - from;
  double g = 1.0, length = rest / count;
  if (count > 1 && first > 0.0 && rest > count * first) {
    // (g^count − 1) / (g − 1) = rest / first: the sum of the lengths first g^i, i < count, is rest.
    const double target = rest / first;
    double lo = 1.0, hi = target;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (!(lo < mid && mid < hi)) break;
      ((std::pow(mid, count) - 1.0) / (mid - 1.0) < target ? lo : hi) = mid;
    }
    g = hi;
    length = first;
  }
  double at = from;
  float lo = from;
  for (int i = 0; i < count; ++i) {
    at += length;
    length *= g;
    const float hi = i + 1 == count ? to : std::min(static_cast<float>(at), to);
    out[i] = lo < hi ? Interval{lo, hi} : Interval{};
    lo = std::max(lo, hi);
  }
}

} // namespace

void windowsPast(float from, double first, float to, int count, Interval* out) {
  if (count < 3) {
    geometricWindows(from, first, to, count, out);
    return;
  }
  const float middle = static_cast<float>(0.5 * (static_cast<double>(from) + to));
  if (!(from < middle && middle < to)) {
    geometricWindows(from, first, to, count, out);
    return;
  }
  // As few as keep each window's growth g within kWindowGrowth, (g^m − 1) / (g − 1) = ratio for
  // m windows: the rest empty (skipped).
  const double ratio = (static_cast<double>(middle) - from) / std::max(first, 1e-300);
  const double windows = std::log((kWindowGrowth - 1.0) * std::max(ratio, 1.0) + 1.0) / std::log(kWindowGrowth);
  const int geometric = std::clamp(static_cast<int>(std::ceil(windows - 1e-9)), 1, count - 2);
  geometricWindows(from, first, middle, geometric, out);
  std::fill(out + geometric, out + count - 2, Interval{});
  geometricWindows(middle, 0.0, to, 2, out + count - 2);
}

// A deep band's T^v (∂g/∂v over the band, the global v, degree-raised back to d so that it takes
// the band's N as T does) from its window's T in double (index k at stride s, lanes j), into `to`
// (T's texel layout, kp texels a row). Why: ∂g/∂v from T with N' in float multiplies T's float
// rounding by Σ_j |N'_qj| <= 2d / (v1 − v0); zoomed in, g changes across a band by less than
// that (Cayley's cubic at ~1e6: a far sheet's T ~ 2.3, its change over the band ~1e-7), and
// every such normal was uncertain. In double the differences keep ~1e-8 of it. Returns its bound
// e^v on each coefficient: the differences take T's, e S (`error`), and its rounding to double,
// 2^-52 |T|, through d / (v1 − v0) twice; their own rounding 2^-50 |T^v| at most.
float derivativeInV(const std::vector<double>& x, int n, int s, double length, double error, float* to, int kp) {
  const int d = n - 1;
  std::vector<double> slope(static_cast<std::size_t>(d));
  double largestT = 0.0, largest = 0.0;
  for (int k = 0; k < n; ++k) {
    const double* row = x.data() + static_cast<std::ptrdiff_t>(k) * s;
    for (int j = 0; j < n; ++j) largestT = std::max(largestT, std::fabs(row[j]));
    for (int j = 0; j < d; ++j) slope[static_cast<std::size_t>(j)] = d * (row[j + 1] - row[j]) / length;
    for (int j = 0; j <= d; ++j) { // degree d - 1 -> d: (j / d) D_{j-1} + (1 - j / d) D_j
      const double lower = j > 0 ? slope[static_cast<std::size_t>(j - 1)] : 0.0;
      const double upper = j < d ? slope[static_cast<std::size_t>(j)] : 0.0;
      const double e = (j * lower + (d - j) * upper) / d;
      largest = std::max(largest, std::fabs(e));
      to[static_cast<std::size_t>(j) * kp * 4 + k] = static_cast<float>(e);
    }
  }
  for (int j = 0; j < n; ++j) std::fill(to + static_cast<std::size_t>(j) * kp * 4 + n, to + (j + 1) * kp * 4, 0.0f);
  const double bound = 2.0 * d / length * (error * (1.0 + 1e-12) + 0x1p-52 * largestT) + 0x1p-50 * largest;
  return std::max(static_cast<float>(bound * (1.0 + 1e-5) * kFloatRoundUp), 1e-37f);
}

// A float at most x, and one ulp of float below it (more than a double's rounding of x).
float floatBelow(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return std::nextafter(f, -std::numeric_limits<float>::infinity());
}
float floatAbove(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return std::nextafter(f, std::numeric_limits<float>::infinity());
}

namespace {

// a b for a double b: the high part's product exactly (its error by std::fma: an instruction in
// lerpRow's AVX2 clone, libm's exact fma in the portable one; the same doubles as twoProd's
// Dekker product), the low part's in double.
inline DoubleDouble scaled(const DoubleDouble& a, double b) {
  const double p = a.hi * b;
  return dd::quickTwoSum(p, std::fma(a.hi, b, -p) + a.lo * b);
}

// to_l <- (1 − w) to_l + w from_l over a row of lanes, w in [0, 1] a double (from's weight,
// `keep` false) or 1 − w (to's, `keep` true): as a + v (b − a) with v the smaller weight, exact
// (the other is 1 − v, exact where it is at least 1/2), a DD product by a double and two sums
// instead of two DD products and a sum. Its rounding, with ε = 2^-104 and v the smaller
// weight (a the nearer end, b the other): the difference ε (|a| + |b|) v, the product ε v |b − a|,
// the sum ε (|a| + v |b − a|), together ε ((1 + 3v) |a| + 3v |b|) <= 5ε ((1 − v) |a| + v |b|)
// (1 + 3v <= 5 (1 − v) for v <= 1/2): a level stays within 2^-100 of the convex combination of |·|.
SC_SIMD_CLONES void lerpRow(DoubleDouble* __restrict to, const DoubleDouble* __restrict from, int count, double w,
                            bool keep) {
  const bool towardFrom = keep ? w >= 0.5 : w <= 0.5; // from's weight is the smaller
  const double v = keep ? (towardFrom ? 1.0 - w : w) : (towardFrom ? w : 1.0 - w);
  if (towardFrom)
    for (int l = 0; l < count; ++l) to[l] = sumOf(to[l], scaled(sumOf(from[l], -to[l]), v));
  else
    for (int l = 0; l < count; ++l) to[l] = sumOf(from[l], scaled(sumOf(to[l], -from[l]), v));
}

} // namespace

void restrictExtended(DoubleDouble* x, int n, int s, int count, double a, double b) {
  const int d = n - 1;
  if (b < 1.0) {
    for (int r = 1; r <= d; ++r)
      for (int k = d; k >= r; --k) {
        DoubleDouble* to = x + static_cast<std::ptrdiff_t>(k) * s;
        lerpRow(to, to - s, count, b, true); // x_k <- (1 − b) x_{k−1} + b x_k
      }
  }
  if (!(a > 0.0)) return;
  const double t = a / b;
  for (int r = 1; r <= d; ++r)
    for (int k = 0; k <= d - r; ++k) {
      DoubleDouble* to = x + static_cast<std::ptrdiff_t>(k) * s;
      lerpRow(to, to + s, count, t, false);
    }
}

void splitExtended(DoubleDouble* x, DoubleDouble* left, int n, int s, int count, double t) {
  const int d = n - 1;
  std::copy_n(x, count, left);
  for (int r = 1; r <= d; ++r) {
    for (int k = 0; k <= d - r; ++k) {
      DoubleDouble* to = x + static_cast<std::ptrdiff_t>(k) * s;
      lerpRow(to, to + s, count, t, false);
    }
    std::copy_n(x, count, left + static_cast<std::ptrdiff_t>(r) * s);
  }
}

// Σ_l m_l x_l over the bands' layout (l-major blocks of nl), in double-double.
void contractExtended(const std::vector<DoubleDouble>& x, const DoubleDouble* m, int n, std::size_t nl,
                      std::vector<DoubleDouble>& out) {
  out.assign(nl, DoubleDouble(0.0));
  for (int l = 0; l < n; ++l) {
    const DoubleDouble* xl = x.data() + static_cast<std::size_t>(l) * nl;
    for (std::size_t kj = 0; kj < nl; ++kj) out[kj] += m[l] * xl[kj];
  }
}

} // namespace sc
