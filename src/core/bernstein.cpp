#include "core/bernstein.h"

#include <numbers>

namespace sc {

double binomial(int n, int k) {
  // Pascal's triangle once; every entry is an integer below 2^63, exact or rounded once.
  static const auto table = [] {
    std::array<std::array<double, kMaxBernsteinDegree + 1>, kMaxBernsteinDegree + 1> t{};
    for (int i = 0; i <= kMaxBernsteinDegree; ++i) {
      t[i][0] = t[i][i] = 1.0;
      for (int j = 1; j < i; ++j) t[i][j] = t[i - 1][j - 1] + t[i - 1][j];
    }
    return t;
  }();
  if (k < 0 || k > n || n < 0 || n > kMaxBernsteinDegree) return 0.0;
  return table[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)];
}

double chebyshevNode(int d, int p) {
  return 0.5 * (1.0 - std::cos((2.0 * p + 1.0) * std::numbers::pi / (2.0 * d + 2.0)));
}

} // namespace sc
