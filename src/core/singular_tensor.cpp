#include "core/singular_tensor.h"

#include <algorithm>
#include <cmath>

namespace sc::singular {
namespace {

double binomial(int n, int k) {
  static const auto table = [] {
    std::array<std::array<double, 41>, 41> c{};
    for (int i = 0; i <= 40; ++i) {
      c[i][0] = 1.0;
      for (int j = 1; j <= i; ++j) c[i][j] = c[i - 1][j - 1] + (j < i ? c[i - 1][j] : 0.0);
    }
    return c;
  }();
  return table[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)];
}

// Where entry (i, j, k) goes among the rows for `axis` (gather, scatter).
std::size_t rowIndex(const Layout& L, int axis, int i, int j, int k) {
  const std::size_t n = static_cast<std::size_t>(L.n);
  const std::size_t row = static_cast<std::size_t>(axis == 0 ? i : axis == 1 ? j : k);
  const std::size_t col = axis == 0   ? static_cast<std::size_t>(j) * n + static_cast<std::size_t>(k)
                          : axis == 1 ? static_cast<std::size_t>(i) * n + static_cast<std::size_t>(k)
                                      : static_cast<std::size_t>(i) * n + static_cast<std::size_t>(j);
  return row * n * n + col;
}

// The tensor's entries as n rows of n^2, the row the index along `axis`, the column the other
// two: de Casteljau then works on whole rows (a loop the compiler vectorises), not on lines of
// 13 entries strided across the tensor.
void gather(const std::vector<double>& t, const Layout& L, int axis, std::vector<double>& rows) {
  rows.resize(t.size());
  for (int i = 0; i < L.n; ++i)
    for (int j = 0; j < L.n; ++j)
      for (int k = 0; k < L.n; ++k) rows[rowIndex(L, axis, i, j, k)] = t[L.at(i, j, k)];
}

void scatter(const std::vector<double>& rows, const Layout& L, int axis, std::vector<double>& t) {
  t.resize(rows.size());
  for (int i = 0; i < L.n; ++i)
    for (int j = 0; j < L.n; ++j)
      for (int k = 0; k < L.n; ++k) t[L.at(i, j, k)] = rows[rowIndex(L, axis, i, j, k)];
}

// Along one axis of t (n^3): x = o + w s, then the power basis in s to Bernstein's, as one
// n x n matrix applied to the tensor's rows: b_i = sum_k M_ik a_k with
// M_ik = sum_{j <= min(i, k)} C(i, j) / C(d, j) w^j C(k, j) o^(k - j)
// (a_k x^k = a_k sum_j C(k, j) o^(k-j) w^j s^j, and s^j = sum_{i >= j} C(i, j) / C(d, j) B_i(s)).
// With |o| for o every entry of M is at least |M|'s, so the magnitudes' tensor bounds the sums
// of |M_ik a_k| that the rounding is relative to.
void convertAxis(std::vector<double>& t, const Layout& L, int axis, double o, double w) {
  const int n = L.n, d = n - 1;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  std::vector<double> op(static_cast<std::size_t>(n)), wp(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    op[static_cast<std::size_t>(i)] = std::pow(o, i);
    wp[static_cast<std::size_t>(i)] = std::pow(w, i);
  }
  std::vector<double> M(nn, 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      double v = 0.0;
      for (int j = 0; j <= std::min(i, k); ++j)
        v += binomial(i, j) / binomial(d, j) * wp[static_cast<std::size_t>(j)] * binomial(k, j) * op[static_cast<std::size_t>(k - j)];
      M[static_cast<std::size_t>(i) * n + k] = v;
    }
  thread_local std::vector<double> rows, out;
  if (axis == 0) rows = t;
  else gather(t, L, axis, rows);
  out.assign(rows.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    double* o_row = out.data() + static_cast<std::size_t>(i) * nn;
    for (int k = 0; k < n; ++k) {
      const double m = M[static_cast<std::size_t>(i) * n + k];
      if (m == 0.0) continue;
      const double* a_row = rows.data() + static_cast<std::size_t>(k) * nn;
      for (std::size_t q = 0; q < nn; ++q) o_row[q] += m * a_row[q];
    }
  }
  if (axis == 0) t = out;
  else scatter(out, L, axis, t);
}

} // namespace

Poly polyOf(const expr::Expansion& f) {
  Poly p;
  for (const auto& [key, t] : f)
    if (t.coefficient != 0.0)
      p.push_back({{static_cast<int>(key & 1023u), static_cast<int>(key >> 10 & 1023u), static_cast<int>(key >> 20 & 1023u)},
                   t.coefficient, std::max(t.magnitude, std::fabs(t.coefficient))});
  return p;
}

Poly derivative(const Poly& p, int axis) {
  Poly d;
  for (const Term& t : p)
    if (t.e[axis] > 0) {
      Term s = t;
      s.c *= t.e[axis];
      s.m *= t.e[axis];
      --s.e[axis];
      d.push_back(s);
    }
  return d;
}

Tensor bernstein(const Poly& p, const Layout& L, const glm::dvec3& o, double w) {
  std::vector<double> t(L.size(), 0.0), a(L.size(), 0.0);
  for (const Term& term : p) {
    t[L.at(term.e[0], term.e[1], term.e[2])] += term.c;
    a[L.at(term.e[0], term.e[1], term.e[2])] += term.m;
  }
  for (int axis = 0; axis < 3; ++axis) {
    convertAxis(t, L, axis, o[axis], w);
    convertAxis(a, L, axis, std::fabs(o[axis]), w); // the same sums of magnitudes: no cancellation
  }
  double m = 0.0;
  for (double v : a) m = std::max(m, std::fabs(v));
  // Each coefficient: an axis's product with M rounds n times and M's entries carry n + 3
  // more (12 n over the three axes), and its own error (8 d u m).
  return {t, (12.0 * L.n + 8.0 * L.n) * kUnit * m};
}


void splitAxis(const Tensor& in, const Layout& L, int axis, Tensor& lo, Tensor& hi) {
  const int n = L.n;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  double m = 0.0;
  for (double v : in.b) m = std::max(m, std::fabs(v));
  lo.error = hi.error = in.error + n * kUnit * m;
  thread_local std::vector<double> c, a, b;
  if (axis == 0) c = in.b; // already rows
  else gather(in.b, L, axis, c);
  a.resize(c.size());
  b.resize(c.size());
  for (int r = 0; r < n; ++r) {
    const std::size_t first = 0, last = static_cast<std::size_t>(n - 1 - r) * nn;
    std::copy_n(c.begin() + static_cast<std::ptrdiff_t>(first), nn, a.begin() + static_cast<std::ptrdiff_t>(r * nn));
    std::copy_n(c.begin() + static_cast<std::ptrdiff_t>(last), nn, b.begin() + static_cast<std::ptrdiff_t>(last));
    for (int i = 0; i + 1 < n - r; ++i) {
      double* row = c.data() + static_cast<std::size_t>(i) * nn;
      const double* next = row + nn;
      for (std::size_t q = 0; q < nn; ++q) row[q] = 0.5 * (row[q] + next[q]);
    }
  }
  if (axis == 0) {
    lo.b = a;
    hi.b = b;
  } else {
    scatter(a, L, axis, lo.b);
    scatter(b, L, axis, hi.b);
  }
}

bool certainlyNonZero(const Tensor& t) {
  // Stops at the first pair of coefficients beyond the error on both sides (most boxes kept).
  bool above = false, below = false;
  for (double v : t.b) {
    above = above || v > -t.error;
    below = below || v < t.error;
    if (above && below) return false;
  }
  return true;
}

bool gradientCertainlyNonZero(const Tensor g[3], const glm::dvec3& n) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, size = 0.0;
  for (std::size_t k = 0; k < g[0].b.size(); ++k) {
    const double v = n.x * g[0].b[k] + n.y * g[1].b[k] + n.z * g[2].b[k];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    size = std::max(size, std::fabs(n.x * g[0].b[k]) + std::fabs(n.y * g[1].b[k]) + std::fabs(n.z * g[2].b[k]));
  }
  const double error = std::fabs(n.x) * g[0].error + std::fabs(n.y) * g[1].error + std::fabs(n.z) * g[2].error +
                       6.0 * kUnit * size;
  return lo > error || hi < -error;
}

} // namespace sc::singular
