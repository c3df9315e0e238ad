#include "core/deep_bands.h"

#include "core/column_bands.h"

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
// beyond e: then neither x nor any polynomial within e of it has a zero on its box.
bool oneSign(const double* x, int n, int s, double e) {
  bool positive = true, negative = true;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const double v = x[static_cast<std::ptrdiff_t>(k) * s + j];
      positive = positive && v > e;
      negative = negative && v < -e;
    }
  return positive || negative;
}

} // namespace

FirstRun firstRun(const double* x, int n, int lanes, double e0, double de, double piece, std::vector<double>& stack) {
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
    if (node.lo >= limit) return run;
    double* here = stack.data() + (nodes.size() - 1) * nl;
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
    splitBernstein(here, here + nl, n, lanes, lanes, 0.5);
    nodes.back() = {middle, node.hi, node.depth + 1};
    nodes.push_back({node.lo, middle, node.depth + 1});
  }
  return run;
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

void restrictExtended(DoubleDouble* x, int n, int s, int count, double a, double b) {
  const int d = n - 1;
  if (b < 1.0) {
    const DoubleDouble t(b), o = DoubleDouble(1.0) - t;
    for (int r = 1; r <= d; ++r)
      for (int k = d; k >= r; --k) {
        DoubleDouble* to = x + static_cast<std::ptrdiff_t>(k) * s;
        for (int l = 0; l < count; ++l) to[l] = t * to[l] + o * to[l - s];
      }
  }
  if (!(a > 0.0)) return;
  const DoubleDouble t(a / b), o = DoubleDouble(1.0) - t;
  for (int r = 1; r <= d; ++r)
    for (int k = 0; k <= d - r; ++k) {
      DoubleDouble* to = x + static_cast<std::ptrdiff_t>(k) * s;
      for (int l = 0; l < count; ++l) to[l] = o * to[l] + t * to[l + s];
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
