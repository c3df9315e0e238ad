// Bernstein polynomials of degree d on [0, 1]:  B^d_i(t) = C(d,i) t^i (1-t)^(d-i).
//
// Properties the method relies on: Σ_i B_i = 1 and B_i >= 0 on [0,1] (so a polynomial lies in
// the convex hull of its control points (i/d, c_i)); r(0) = c_0, r(1) = c_d; de Casteljau's
// algorithm splits r at any t into Bernstein polynomials on [0,t] and [t,1].
// These are the CPU twins of shaders/lib/bernstein.glsl: same names, same steps.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>

namespace sc {

inline constexpr int kMaxBernsteinDegree = 64;

// C(n, k) in double, exact for n <= 64 up to rounding of the largest entries (C(64,32) ~ 1.8e18).
double binomial(int n, int k);

// out[i] = B^d_i(t), i = 0..d.
template <class Real> void bernsteinBasis(int d, Real t, Real* out) {
  // t^i and (1-t)^(d-i) built up incrementally: d multiplications each, no pow().
  const Real s = Real(1) - t;
  Real tp = Real(1);
  for (int i = 0; i <= d; ++i) {
    out[i] = static_cast<Real>(binomial(d, i)) * tp;
    tp *= t;
  }
  Real sp = Real(1);
  for (int i = d; i >= 0; --i) {
    out[i] *= sp;
    sp *= s;
  }
}

// out[i] = d/dt B^d_i(t) = d (B^{d-1}_{i-1}(t) - B^{d-1}_i(t)).
template <class Real> void bernsteinDerivativeBasis(int d, Real t, Real* out) {
  if (d == 0) {
    out[0] = Real(0);
    return;
  }
  std::array<Real, kMaxBernsteinDegree + 1> lower{};
  bernsteinBasis(d - 1, t, lower.data());
  for (int i = 0; i <= d; ++i) {
    const Real left = i > 0 ? lower[static_cast<std::size_t>(i - 1)] : Real(0);
    const Real right = i < d ? lower[static_cast<std::size_t>(i)] : Real(0);
    out[i] = static_cast<Real>(d) * (left - right);
  }
}

// r(t) = Σ c_i B^d_i(t), by de Casteljau (O(d^2)): the reference the O(d) scheme is tested
// against.
template <class Real> Real evaluateBernsteinDeCasteljau(const Real* c, int d, Real t) {
  std::array<Real, kMaxBernsteinDegree + 1> b{};
  for (int i = 0; i <= d; ++i) b[static_cast<std::size_t>(i)] = c[i];
  const Real s = Real(1) - t;
  for (int level = 1; level <= d; ++level)
    for (int i = 0; i <= d - level; ++i)
      b[static_cast<std::size_t>(i)] = s * b[static_cast<std::size_t>(i)] + t * b[static_cast<std::size_t>(i + 1)];
  return b[0];
}

// r(t) = Σ c_i B^d_i(t) by the Volk–Schumaker scheme: Horner in s = 1 - t with t^k and C(d,k)
// built up on the way, O(d). No division by t or s, so it is stable on all of [0,1] (its
// error stays within a small multiple of de Casteljau's: tests/bernstein_test.cpp).
// Always inlined: where d is a constant (the degree-specialised finders, core/certified_root.h)
// the loop unrolls and 1/k folds to constants; a division a step was most of a Newton step.
template <class Real> [[gnu::always_inline]] inline Real evaluateBernstein(const Real* c, int d, Real t) {
  if (d == 0) return c[0];
  const Real s = Real(1) - t;
  Real power = Real(1); // t^k
  Real binom = Real(1); // C(d, k)
  Real acc = c[0] * s;
  for (int k = 1; k < d; ++k) {
    power *= t;
    binom = binom * static_cast<Real>(d - k + 1) * (Real(1) / static_cast<Real>(k));
    acc = (acc + power * binom * c[k]) * s;
  }
  return acc + power * t * c[d];
}

// r'(t) = d Σ (c_{i+1} - c_i) B^{d-1}_i(t): evaluateBernstein's scheme on the differences, taken
// as it goes (the same operations as on an array of them; zeroing such an array of 65 cost
// more than the sum, once per hit).
template <class Real> Real evaluateBernsteinDerivative(const Real* c, int d, Real t) {
  if (d == 0) return Real(0);
  const int e = d - 1;
  if (e == 0) return static_cast<Real>(d) * (c[1] - c[0]);
  const Real s = Real(1) - t;
  Real power = Real(1); // t^k
  Real binom = Real(1); // C(e, k)
  Real acc = (c[1] - c[0]) * s;
  for (int k = 1; k < e; ++k) {
    power *= t;
    binom = binom * static_cast<Real>(e - k + 1) * (Real(1) / static_cast<Real>(k));
    acc = (acc + power * binom * (c[k + 1] - c[k])) * s;
  }
  return static_cast<Real>(d) * (acc + power * t * (c[d] - c[e]));
}

// Splits r at t: left holds the coefficients of r on [0,t], right those on [t,1] (each
// reparameterized to [0,1]). left or right may alias c.
template <class Real> void deCasteljauSplit(const Real* c, int d, Real t, Real* left, Real* right) {
  std::array<Real, kMaxBernsteinDegree + 1> b{};
  for (int i = 0; i <= d; ++i) b[static_cast<std::size_t>(i)] = c[i];
  const Real s = Real(1) - t;
  std::array<Real, kMaxBernsteinDegree + 1> l{};
  l[0] = b[0];
  right[d] = b[static_cast<std::size_t>(d)];
  for (int level = 1; level <= d; ++level) {
    for (int i = 0; i <= d - level; ++i)
      b[static_cast<std::size_t>(i)] = s * b[static_cast<std::size_t>(i)] + t * b[static_cast<std::size_t>(i + 1)];
    l[static_cast<std::size_t>(level)] = b[0];
    right[d - level] = b[static_cast<std::size_t>(d - level)];
  }
  for (int i = 0; i <= d; ++i) left[i] = l[static_cast<std::size_t>(i)];
}

// The coefficients of r restricted to [a, b] within [0, 1] (two splits).
template <class Real> void restrictBernstein(Real* c, int d, Real a, Real b) {
  std::array<Real, kMaxBernsteinDegree + 1> scratch{};
  if (b < Real(1)) deCasteljauSplit(c, d, b, c, scratch.data());     // c now on [0, b]
  if (a > Real(0)) deCasteljauSplit(c, d, a / b, scratch.data(), c); // c now on [a, b]
}

// d+1 Chebyshev nodes on [0,1]: x_p = (1 - cos((2p+1)π / (2d+2))) / 2, increasing in p.
double chebyshevNode(int d, int p);

} // namespace sc
