// Bernstein polynomials with known roots, for the root finder's tests (root_finder_test.cpp)
// and its GLSL twin's (gpu_twin_test.cpp).
#pragma once

#include "core/bernstein.h"

#include <vector>

namespace sc::test {

// Bernstein coefficients of scale · Π (w - r_i) on [0,1], by multiplying the Bernstein forms
// of the linear factors (degree elevation by products), no interpolation.
inline std::vector<double> fromRoots(const std::vector<double>& roots, double scale = 1.0) {
  std::vector<double> c{scale};
  for (double r : roots) {
    // (w - r) = -r B0^1 + (1 - r) B1^1; product of degree m and 1 in Bernstein form.
    const int m = static_cast<int>(c.size()) - 1;
    std::vector<double> out(c.size() + 1, 0.0);
    for (int i = 0; i <= m; ++i) {
      const double bi = binomial(m, i);
      out[static_cast<std::size_t>(i)] += c[static_cast<std::size_t>(i)] * bi * (-r) / binomial(m + 1, i);
      out[static_cast<std::size_t>(i + 1)] += c[static_cast<std::size_t>(i)] * bi * (1 - r) / binomial(m + 1, i + 1);
    }
    c = out;
  }
  return c;
}

} // namespace sc::test
