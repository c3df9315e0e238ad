// The polynomials of the singular points' search (core/singular_points.h): f's monomials with
// their magnitudes, and their tensor Bernstein coefficients over a box with a bound on their
// error, halved by de Casteljau. GL-free.
#pragma once

#include "core/expr/expand.h"

#include <glm/vec3.hpp>

#include <array>
#include <limits>
#include <vector>

namespace sc::singular {

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2; // u, double's unit roundoff

struct Term {
  std::array<int, 3> e;
  double c, m; // coefficient, its magnitude (core/expr/expand.h: its error is a few u m)
};
using Poly = std::vector<Term>;

Poly polyOf(const expr::Expansion& f);
Poly derivative(const Poly& p, int axis);

// A polynomial's tensor Bernstein coefficients of degree d in each variable over a box, and a
// bound on their error.
struct Tensor {
  std::vector<double> b;
  double error = 0.0;
};

struct Layout {
  int n; // d + 1
  std::size_t at(int i, int j, int k) const { return (static_cast<std::size_t>(i) * n + j) * n + k; }
  std::size_t size() const { return static_cast<std::size_t>(n) * n * n; }
  std::size_t stride(int axis) const { return axis == 0 ? static_cast<std::size_t>(n) * n : axis == 1 ? n : 1; }
};

// p over the cube [o, o + w]^3: exact conversion in real arithmetic, its rounding bounded.
Tensor bernstein(const Poly& p, const Layout& L, const glm::dvec3& o, double w);
// de Casteljau at 1/2 along an axis: the two halves; the error grows by n u max|b|.
void splitAxis(const Tensor& in, const Layout& L, int axis, Tensor& lo, Tensor& hi);
// Whether the polynomial certainly keeps one sign on the box (its coefficients beyond their error).
bool certainlyNonZero(const Tensor& t);
// Whether the gradient certainly is not 0 on the box: its component along the direction n,
// n . (f_x, f_y, f_z), certainly keeps one sign. The combination's Bernstein coefficients are
// the same combination of the three tensors' (the basis is linear), its error theirs weighted
// by |n_a| and the three products' and two sums' roundings. With n the gradient at the box's
// centre this drops every box where the gradient turns by less than about 90 degrees, long
// before one of the three components keeps a sign (on the surface away from its singular points).
bool gradientCertainlyNonZero(const Tensor g[3], const glm::dvec3& n);

} // namespace sc::singular
