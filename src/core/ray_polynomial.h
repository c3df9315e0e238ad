// One ray's polynomial without the frustum form: r(s) = f(a + s (b − a)), s in [0, 1], in the
// Bernstein basis of its degree, by Bernstein arithmetic on the formula's tape in double-double,
// every coefficient with a rigorous bound on its rounding error (docs/method.md §8).
//
// Why: the frustum form interpolates f over the whole frustum. At high degree f reaches 10^26
// at the frustum's far corners (Chmutov's T_40 in a clip sphere of radius 1.3) while it is O(1)
// where the surface is; the samples' double-double rounding there (~10^-6) comes back through
// Ω^-1 along three axes as O(1) errors in the ray values, so the frustum form's rays cannot be
// certified. Here nothing is interpolated: x, y, z along the segment are Bernstein
// polynomials of degree 1 (the segment's ends), and sums, products and degree elevations of
// Bernstein polynomials have non-negative weights that sum to one, so each coefficient's
// rounding error is bounded by the same operations on the absolute values:
//   product   h_k = Σ_{i+j=k} C(a,i) C(b,j) / C(a+b,k) f_i g_j
//             e^h_k <= Σ w_ij (|f_i| e^g_j + e^f_i (|g_j| + e^g_j) + (n_k + 4) ε |f_i| |g_j|)
//   elevation the product with the all-ones polynomial of degree b − a
//   sum       e^h_k <= e^f_k + e^g_k + ε (|f_k| + e^f_k + |g_k| + e^g_k)
// with ε = 2^-100 for one double-double operation (the published bounds of these algorithms
// are 3u² to 7u², u = 2^-53; 64u² leaves room) and n_k the terms of the sum. The segment is
// short (the clip interval of one ray), so the absolute values stay near the values: at
// Chmutov's T_40 the bound is ~10^-12 where the frustum form's error is ~1.
//
// Cost per ray: Σ over the tape's products of (a+1)(b+1) double-double multiply-adds, ~10^4
// at degree 40 (the CPU renderer uses it for the rays the frustum form cannot certify).
#pragma once

#include "core/bernstein.h"
#include "core/double_double.h"
#include "core/expr/tape.h"

#include <array>
#include <vector>

namespace sc {

struct PointDD {
  DoubleDouble x, y, z;
};

struct RayPolynomial {
  // -1 where the tape has no such form: a degree above kMaxBernsteinDegree on the way, or a
  // division by a non-constant.
  int degree = -1;
  std::array<DoubleDouble, kMaxBernsteinDegree + 1> c{};
  double bound = 0.0; // max_k |ĉ_k − c_k|, rigorous
};

// Per-thread scratch for one tape (holds a polynomial per tape slot).
class RayPolynomialBuilder {
public:
  explicit RayPolynomialBuilder(const expr::Tape& tape);
  RayPolynomial build(const PointDD& a, const PointDD& b);

private:
  struct Poly {
    int degree = 0;
    std::array<DoubleDouble, kMaxBernsteinDegree + 1> c{};
    std::array<double, kMaxBernsteinDegree + 1> e{}; // error bounds
  };
  static void copy(const Poly& from, Poly& to);
  static const Poly& ones(int degree); // 1 = Σ_j B^degree_j
  bool multiply(const Poly& f, const Poly& g, Poly& h) const;
  bool elevate(const Poly& f, int degree, Poly& h) const;
  bool combine(const Poly& f, const Poly& g, bool subtract, Poly& h);

  const expr::Tape& m_tape;
  std::vector<Poly> m_slots;
  Poly m_tmp, m_tmp2, m_result;
};

} // namespace sc
