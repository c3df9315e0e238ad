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

// Along one axis of t (n^3): x = o + w s, then the power basis in s to Bernstein's.
void convertAxis(std::vector<double>& t, const Layout& L, int axis, double o, double w) {
  const int n = L.n, d = n - 1;
  const std::size_t s = L.stride(axis);
  std::vector<double> line(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
  for (std::size_t base = 0; base < t.size(); ++base) {
    if ((base / s) % static_cast<std::size_t>(n) != 0) continue; // the first of its line
    for (int i = 0; i < n; ++i) line[static_cast<std::size_t>(i)] = t[base + static_cast<std::size_t>(i) * s];
    for (int k = 0; k < n; ++k) { // the power coefficient of s^k: sum_i a_i C(i, k) o^(i - k) w^k
      double v = 0.0;
      for (int i = k; i < n; ++i) v += line[static_cast<std::size_t>(i)] * binomial(i, k) * std::pow(o, i - k);
      out[static_cast<std::size_t>(k)] = v * std::pow(w, k);
    }
    for (int i = 0; i < n; ++i) { // b_i = sum_{j <= i} C(i, j) / C(d, j) a_j
      double v = 0.0;
      for (int j = 0; j <= i; ++j) v += binomial(i, j) / binomial(d, j) * out[static_cast<std::size_t>(j)];
      t[base + static_cast<std::size_t>(i) * s] = v;
    }
  }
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
  // Each coefficient: 2 n roundings an axis and a stage (12 n), and its own error (8 d u m).
  return {t, (12.0 * L.n + 8.0 * L.n) * kUnit * m};
}

void splitAxis(const Tensor& in, const Layout& L, int axis, Tensor& lo, Tensor& hi) {
  const int n = L.n;
  const std::size_t s = L.stride(axis);
  lo.b.assign(in.b.size(), 0.0);
  hi.b.assign(in.b.size(), 0.0);
  double m = 0.0;
  for (double v : in.b) m = std::max(m, std::fabs(v));
  lo.error = hi.error = in.error + n * kUnit * m;
  std::vector<double> c(static_cast<std::size_t>(n));
  for (std::size_t base = 0; base < in.b.size(); ++base) {
    if ((base / s) % static_cast<std::size_t>(n) != 0) continue;
    for (int i = 0; i < n; ++i) c[static_cast<std::size_t>(i)] = in.b[base + static_cast<std::size_t>(i) * s];
    for (int r = 0; r < n; ++r) {
      lo.b[base + static_cast<std::size_t>(r) * s] = c[0];
      hi.b[base + static_cast<std::size_t>(n - 1 - r) * s] = c[static_cast<std::size_t>(n - 1 - r)];
      for (int i = 0; i + 1 < n - r; ++i) c[static_cast<std::size_t>(i)] = 0.5 * (c[static_cast<std::size_t>(i)] + c[static_cast<std::size_t>(i) + 1]);
    }
  }
}

bool certainlyNonZero(const Tensor& t) {
  const auto [mn, mx] = std::minmax_element(t.b.begin(), t.b.end());
  return *mn > t.error || *mx < -t.error;
}

} // namespace sc::singular
