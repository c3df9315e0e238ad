#include "core/deep_bands.h"

#include "core/column_bands.h"
#include "core/simd_clones.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sc {
namespace {

// Past the run's first piece, pieces up to 2^kWholeLevels leaf pieces wide are kept whole
// (firstRunOf): wider ones leave the run longer than its roots, and its window's float
// decides fewer rays (docs/benchmarks.md, "Behind the code", has what each width cost).
constexpr int kWholeLevels = 2;
// a + b with the low parts summed in double (Dekker's sum, QD's "sloppy" add): within
// 2^-104 (|a| + |b|) rather than of |a + b|, which is all a convex combination's bound asks, in
// half the operations of operator+.
inline DoubleDouble sumOf(const DoubleDouble& a, const DoubleDouble& b) {
  const DoubleDouble s = dd::twoSum(a.hi, b.hi);
  return dd::quickTwoSum(s.hi, s.lo + (a.lo + b.lo));
}

// The search's stack of pieces in double: a piece's coefficients are nl doubles (index k at
// stride `lanes`, lanes j < n).
struct InDouble {
  static constexpr std::size_t kParts = 1;
  static const double* lowOf(const double*, std::size_t) { return nullptr; }
  // here becomes its part on [1/2, 1], `left` (the next piece of the stack) its part on
  // [0, 1/2], over whole rows of lanes (AVX2 vectors).
  static void split(double* here, double* left, int n, int lanes, std::size_t) {
    splitBernstein(here, left, n, lanes, lanes, 0.5);
  }
};

// here_l <- (here_l + next_l) / 2 in double-double over a row (high parts, low parts): the sum
// Dekker's (sumOf), the halving exact, within 2^-104 of |a| + |b| over 2.
SC_SIMD_CLONES void halveRow(double* __restrict hi, double* __restrict lo, const double* __restrict nextHi,
                             const double* __restrict nextLo, int count) {
  for (int l = 0; l < count; ++l) {
    const DoubleDouble sum = sumOf(DoubleDouble{hi[l], lo[l]}, DoubleDouble{nextHi[l], nextLo[l]});
    hi[l] = 0.5 * sum.hi;
    lo[l] = 0.5 * sum.lo;
  }
}

// The same in double-double: a piece is 2 nl doubles, its high parts then its low parts (as
// DoubleDoubles: the splits run over whole vectors of each). The splits run over the n lanes
// that hold coefficients; the others are never read.
struct InDoubleDouble {
  static constexpr std::size_t kParts = 2;
  static const double* lowOf(const double* x, std::size_t nl) { return x + nl; }
  static void split(double* here, double* left, int n, int lanes, std::size_t nl) {
    const int d = n - 1;
    const auto keepLeft = [&](int r) {
      std::copy_n(here, n, left + static_cast<std::ptrdiff_t>(r) * lanes);
      std::copy_n(here + nl, n, left + nl + static_cast<std::ptrdiff_t>(r) * lanes);
    };
    keepLeft(0);
    for (int r = 1; r <= d; ++r) {
      for (int k = 0; k <= d - r; ++k) {
        double* row = here + static_cast<std::ptrdiff_t>(k) * lanes;
        halveRow(row, row + nl, row + lanes, row + nl + lanes, n);
      }
      keepLeft(r);
    }
  }
};

// firstRun's search, its first piece's coefficients already at stack[0] (Store's layout).
template <class Store>
FirstRun firstRunOf(int n, int lanes, double e0, double de, int maxDepth, int runPieces, std::vector<double>& stack) {
  const std::size_t nl = static_cast<std::size_t>(n) * lanes, size = Store::kParts * nl;
  struct Node {
    double lo, hi;
    int depth;
  };
  std::vector<Node> nodes{{0.0, 1.0, 0}}; // nodes[i]'s coefficients at stack[i size]
  FirstRun run;
  double limit = 2.0; // a + runPieces pieces, once a is found
  while (!nodes.empty()) {
    const Node node = nodes.back();
    if (node.lo >= limit) {
      run.full = run.b >= limit;
      run.closed = true;
      return run;
    }
    double* here = stack.data() + (nodes.size() - 1) * size;
    if (hasOneSign(here, Store::lowOf(here, nl), n, lanes, e0 + de * node.depth)) {
      nodes.pop_back();
      continue;
    }
    // Past a, a small piece that ends before the run's end is kept whole: what it holds
    // decides b only, and b may be anything from a on (the windows past the run tile [b, w1]),
    // so halving it down to `piece` would cost splits and only tighten the run. The pieces
    // that reach the run's end are halved, so `full` says whether its last piece may hold a
    // root.
    if (node.depth >= maxDepth || (run.found && node.hi < limit && node.depth >= maxDepth - kWholeLevels)) {
      if (!run.found) {
        run.a = node.lo;
        limit = node.lo + runPieces * (node.hi - node.lo);
      }
      run.found = true;
      run.b = node.hi;
      nodes.pop_back();
      continue;
    }
    // here becomes the right half, the left goes on top: the next popped.
    const double middle = 0.5 * (node.lo + node.hi);
    Store::split(here, here + size, n, lanes, nl);
    nodes.back() = {middle, node.hi, node.depth + 1};
    nodes.push_back({node.lo, middle, node.depth + 1});
  }
  run.closed = run.found && limit <= 1.0;
  return run;
}

// The search's depth: pieces `piece` wide.
int depthOf(double piece) { return std::clamp(static_cast<int>(std::ceil(-std::log2(piece))), 1, 60); }

} // namespace

int certainSign(const double* hi, const double* lo, int count, double e) {
  bool notPositive = false, notNegative = false; // no branch a value: the row runs over lanes
  if (lo)
    for (int j = 0; j < count; ++j) {
      const double v = hi[j] + lo[j], margin = 0x1p-51 * std::fabs(v);
      notPositive |= !(v - margin > e);
      notNegative |= !(v + margin < -e);
    }
  else
    for (int j = 0; j < count; ++j) {
      notPositive |= !(hi[j] > e);
      notNegative |= !(hi[j] < -e);
    }
  return !notPositive ? 1 : !notNegative ? -1 : 0;
}

bool hasOneSign(const double* hi, const double* lo, int n, int s, double e) {
  // Row by row, done at the first row whose sign differs (most of the search's boxes that hold
  // the surface show both signs early).
  const int first = certainSign(hi, lo, n, e);
  for (int k = 1; k < n && first != 0; ++k) {
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(k) * s;
    if (certainSign(hi + at, lo ? lo + at : nullptr, n, e) != first) return false;
  }
  return first != 0;
}

FirstRun firstRun(const double* x, int n, int lanes, double e0, double de, double piece, std::vector<double>& stack,
                  int runPieces) {
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const int maxDepth = depthOf(piece);
  stack.resize(nl * (maxDepth + 2));
  std::copy_n(x, nl, stack.begin());
  return firstRunOf<InDouble>(n, lanes, e0, de, maxDepth, runPieces, stack);
}

FirstRun firstRun(const DoubleDoubles& x, int n, int stride, double e0, double de, double piece,
                  std::vector<double>& stack) {
  const std::size_t nl = static_cast<std::size_t>(n) * n; // the stack's rows: n lanes
  const int maxDepth = depthOf(piece);
  stack.resize(2 * nl * (maxDepth + 2));
  for (int k = 0; k < n; ++k) {
    const std::size_t from = static_cast<std::size_t>(k) * stride, to = static_cast<std::size_t>(k) * n;
    std::copy_n(x.hi.begin() + from, n, stack.begin() + to);
    std::copy_n(x.lo.begin() + from, n, stack.begin() + nl + to);
  }
  return firstRunOf<InDoubleDouble>(n, n, e0, de, maxDepth, kRunPieces, stack);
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
    // Σ_{i < count} g^i = rest / first: the sum of the lengths first g^i is rest (by Horner's
    // rule: count is at most kDeepBandWindows − 1, and std::pow in the bisection cost more than
    // the rest of the windows).
    const double target = rest / first;
    const auto sumOfPowers = [count](double factor) {
      double sum = 1.0;
      for (int i = 1; i < count; ++i) sum = 1.0 + factor * sum;
      return sum;
    };
    double lo = 1.0, hi = target;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (!(lo < mid && mid < hi)) break;
      (sumOfPowers(mid) < target ? lo : hi) = mid;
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

// to_l <- (1 − w) to_l + w from_l over a row of lanes (high parts hi, low parts lo), w in
// [0, 1] a double (from's weight, `keep` false) or 1 − w (to's, `keep` true): as a + v (b − a)
// with v the smaller weight, exact (the other is 1 − v, exact where it is at least 1/2), a DD
// product by a double and two sums instead of two DD products and a sum. Its rounding, with
// ε = 2^-104 and v the smaller weight (a the nearer end, b the other): the difference
// ε (|a| + |b|) v, the product ε v |b − a|, the sum ε (|a| + v |b − a|), together
// ε ((1 + 3v) |a| + 3v |b|) <= 5ε ((1 − v) |a| + v |b|) (1 + 3v <= 5 (1 − v) for v <= 1/2): a
// level stays within 2^-100 of the convex combination of |·|.
SC_SIMD_CLONES void lerpRow(double* __restrict toHi, double* __restrict toLo, const double* __restrict fromHi,
                            const double* __restrict fromLo, int count, double w, bool keep) {
  const bool towardFrom = keep ? w >= 0.5 : w <= 0.5; // from's weight is the smaller
  const double v = keep ? (towardFrom ? 1.0 - w : w) : (towardFrom ? w : 1.0 - w);
  // Two loops, a the nearer end: each runs over whole vectors with no choice per lane.
  if (towardFrom)
    for (int l = 0; l < count; ++l) {
      const DoubleDouble a{toHi[l], toLo[l]}, b{fromHi[l], fromLo[l]};
      const DoubleDouble r = sumOf(a, scaled(sumOf(b, -a), v));
      toHi[l] = r.hi;
      toLo[l] = r.lo;
    }
  else
    for (int l = 0; l < count; ++l) {
      const DoubleDouble a{fromHi[l], fromLo[l]}, b{toHi[l], toLo[l]};
      const DoubleDouble r = sumOf(a, scaled(sumOf(b, -a), v));
      toHi[l] = r.hi;
      toLo[l] = r.lo;
    }
}

// Row k of a DoubleDoubles at stride s.
struct Rows {
  double* hi;
  double* lo;
  int s;
  double* hiOf(int k) const { return hi + static_cast<std::ptrdiff_t>(k) * s; }
  double* loOf(int k) const { return lo + static_cast<std::ptrdiff_t>(k) * s; }
};

void lerpRows(const Rows& x, int to, int from, int count, double w, bool keep) {
  lerpRow(x.hiOf(to), x.loOf(to), x.hiOf(from), x.loOf(from), count, w, keep);
}

} // namespace

void restrictExtended(DoubleDoubles& x, int n, int s, int count, double a, double b) {
  const int d = n - 1;
  const Rows rows{x.hi.data(), x.lo.data(), s};
  if (b < 1.0) {
    for (int r = 1; r <= d; ++r)
      for (int k = d; k >= r; --k) lerpRows(rows, k, k - 1, count, b, true); // x_k <- (1 − b) x_{k−1} + b x_k
  }
  if (!(a > 0.0)) return;
  const double t = a / b;
  for (int r = 1; r <= d; ++r)
    for (int k = 0; k <= d - r; ++k) lerpRows(rows, k, k + 1, count, t, false);
}

void splitExtended(DoubleDoubles& x, DoubleDoubles& left, int n, int s, int count, double t) {
  const int d = n - 1;
  const Rows rows{x.hi.data(), x.lo.data(), s}, into{left.hi.data(), left.lo.data(), s};
  const auto keepLeft = [&](int r) {
    std::copy_n(rows.hiOf(0), count, into.hiOf(r));
    std::copy_n(rows.loOf(0), count, into.loOf(r));
  };
  keepLeft(0);
  for (int r = 1; r <= d; ++r) {
    for (int k = 0; k <= d - r; ++k) lerpRows(rows, k, k + 1, count, t, false);
    keepLeft(r); // the left part's coefficient r
  }
}

namespace {

// a b as operator* has it, the high product's error by std::fma (an instruction in the AVX2
// clone) instead of Dekker's product: both are exact, so these are the same doubles.
inline DoubleDouble productOf(const DoubleDouble& a, const DoubleDouble& b) {
  const double p = a.hi * b.hi;
  return dd::quickTwoSum(p, std::fma(a.hi, b.hi, -p) + (a.hi * b.lo + a.lo * b.hi));
}

// out_j += m x_j over a row of count lanes, in double-double.
SC_SIMD_CLONES void addProductRow(double* __restrict outHi, double* __restrict outLo, const double* __restrict xHi,
                                  const double* __restrict xLo, int count, DoubleDouble m) {
  for (int j = 0; j < count; ++j) {
    const DoubleDouble r = DoubleDouble{outHi[j], outLo[j]} + productOf(m, DoubleDouble{xHi[j], xLo[j]});
    outHi[j] = r.hi;
    outLo[j] = r.lo;
  }
}

} // namespace

// T, and T' beside it where there is a slope (deep_bands.h), in double-double.
void contractExtended(const DoubleDoubles& x, const DoubleDouble* m, const DoubleDouble* slope, int n, int lanes,
                      DoubleDoubles& out) {
  const std::size_t nl = static_cast<std::size_t>(n) * lanes, row = (slope ? 2 : 1) * static_cast<std::size_t>(n);
  out.assign(row * n);
  for (int l = 0; l < n; ++l)
    for (int k = 0; k < n; ++k) {
      const std::size_t from = l * nl + static_cast<std::size_t>(k) * lanes, to = k * row;
      addProductRow(out.hi.data() + to, out.lo.data() + to, x.hi.data() + from, x.lo.data() + from, n, m[l]);
      if (slope)
        addProductRow(out.hi.data() + to + n, out.lo.data() + to + n, x.hi.data() + from, x.lo.data() + from, n,
                      slope[l]);
    }
}

} // namespace sc
