// Chebyshev's T_d(x) as formula text in monomials, from T_{k+1} = 2x T_k - T_{k-1} (integer
// coefficients): the high-degree test surfaces T_d(x) + T_d(y) + T_d(z) + 1 (Chmutov).
#pragma once

#include <string>
#include <vector>

namespace sc::test {

inline std::string chebyshev(int d, char x) {
  std::vector<long long> t0{1}, t1{0, 1};
  for (int k = 1; k < d; ++k) {
    std::vector<long long> t2(t1.size() + 1, 0);
    for (std::size_t i = 0; i < t1.size(); ++i) t2[i + 1] += 2 * t1[i];
    for (std::size_t i = 0; i < t0.size(); ++i) t2[i] -= t0[i];
    t0 = t1;
    t1 = t2;
  }
  std::string s = "(0";
  for (std::size_t i = 0; i < t1.size(); ++i)
    if (t1[i] != 0) s += (t1[i] > 0 ? "+" : "") + std::to_string(t1[i]) + "*" + x + "^" + std::to_string(i);
  return s + ")";
}

// Chmutov's surface T_d(x) + T_d(y) + T_d(z) + 1.
inline std::string chmutov(int d) {
  return chebyshev(d, 'x') + "+" + chebyshev(d, 'y') + "+" + chebyshev(d, 'z') + "+1";
}

} // namespace sc::test
