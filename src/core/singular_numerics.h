// The numerics of the singular points' search (core/singular_points.h): interval enclosures of
// the polynomials, Krawczyk's test for the gradient, and the plain-double point methods
// (Newton's, the Hessian's eigenvalues, the degenerate points' refinement) that need no bound.
// GL-free.
#pragma once

#include "core/expr/tape.h"
#include "core/singular_tensor.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cmath>
#include <optional>

namespace sc::singular {

struct Interval {
  double lo, hi;
  double mid() const { return 0.5 * (lo + hi); }
  double rad() const { return 0.5 * (hi - lo); }
};

struct Problem {
  int degree;
  Layout L;
  Poly f, g[3], h[3][3];
  const expr::Tape* tape = nullptr; // the formula as written, for gradientAtPoint (or none)
};

// p over the box [lo, hi] (a point where lo = hi), with the coefficients' own error.
Interval evaluate(const Poly& p, const glm::dvec3& lo, const glm::dvec3& hi, int degree);

// Krawczyk's test of G = ∇f on the box X = [lo, hi] with H(X) given: 1 a unique zero, -1 none,
// 0 undecided. G(m) from the expansion, or (precise) by gradientAtPoint.
int krawczyk(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, const Interval H[3][3],
             bool precise = false);
// ∇f at a point: an enclosure from the tape in certified double-double (the exact gradient of
// the formula as written, core/expr/tape.h), else from the expansion (its coefficients' own
// rounding, a few u of each term, is then in the width).
void gradientAtPoint(const Problem& P, const glm::dvec3& m, Interval G[3]);
// H(X) from the gradient's Bernstein coefficients on a box of width w: ∂g_a/∂x_c lies within
// d/w times the coefficients' differences along c, each off by at most twice their error.
void hessianOfBox(const Problem& P, const Tensor g[3], double w, Interval H[3][3]);
// H(X) by interval arithmetic on the monomials (for small boxes).
void hessianOfPoint(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, Interval H[3][3]);

// A point's powers x^k, y^k, z^k, k <= 40, and a polynomial at it in plain double.
using Powers = std::array<std::array<double, 41>, 3>;
Powers powersOf(const glm::dvec3& p, int degree);
double valueAt(const Poly& p, const Powers& powers);
glm::dvec3 gradientAt(const Problem& P, const glm::dvec3& p);
// The gradient and the Hessian at p (glm: h[column][row]).
void gradientAndHessian(const Problem& P, const glm::dvec3& p, glm::dvec3& g, glm::dmat3& h);

// Newton's method for ∇f = 0 from p, in double; nothing where it leaves `reach` of p or does
// not converge.
std::optional<glm::dvec3> newton(const Problem& P, glm::dvec3 p, double reach = HUGE_VAL);

// The Hessian's eigenvalues at p, and how many of them are positive.
glm::dvec3 eigenvaluesAt(const Problem& P, const glm::dvec3& p);
int positiveEigenvalues(const Problem& P, const glm::dvec3& p);
// How many of the Hessian's eigenvalues at p are not 0 (see the definition for the measured
// threshold).
int rankAt(const Problem& P, const glm::dvec3& p);

// The critical point of an undecided set in [lo, hi], where the Hessian may be singular: least
// |∇f| (Levenberg-Marquardt), then, for a Hessian of rank `rank` < 3, degenerateNewton's
// regular residuals to double's precision (nothing where that does not converge in the box).
glm::dvec3 leastGradient(const Problem& P, glm::dvec3 p, const glm::dvec3& lo, const glm::dvec3& hi);
std::optional<glm::dvec3> degenerateNewton(const Problem& P, glm::dvec3 p, int rank, const glm::dvec3& lo,
                                           const glm::dvec3& hi);

} // namespace sc::singular
