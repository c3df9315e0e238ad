// Triple-double arithmetic: a value as an unevaluated sum x0 + x1 + x2 of three doubles, each
// below half an ulp of the one before it after renormalization: ~159 bits.
//
// Why: at high degrees (kTripleDoubleDegree, core/frustum_form.h) the frustum form's G in
// double-double is not accurate enough. G = F ×1 Ω^-1 ×2 Ω^-1 ×3 Ω^-1 cancels numbers of the
// size of f at the frustum's far corners (x^40 at a corner 3 from the clip ball's centre: 1e19)
// down to f's size at the surface (~1); double-double's 2^-106 on those leaves G's error ρ S
// above |f| near the surface, and the float finder cannot decide (docs/benchmarks.md, "High
// degrees in triple-double, and their normals from the formula"). 53 bits more put ρ far below it.
// Algorithms: two-sum and two-product (core/double_double.h), the level-three terms summed in
// plain double (their rounding is ~2^-159 of the result), then a renormalization by two-sums
// (not the quick two-sum: the parts may cancel in any order).
#pragma once

#include "core/double_double.h"

#include <cstddef>
#include <vector>

namespace sc {

struct TripleDouble {
  double x0 = 0.0, x1 = 0.0, x2 = 0.0;

  constexpr TripleDouble() = default;
  constexpr TripleDouble(double v) : x0(v) {} // NOLINT: implicit, like a widening
  constexpr TripleDouble(double a, double b, double c) : x0(a), x1(b), x2(c) {}
  constexpr TripleDouble(DoubleDouble v) : x0(v.hi), x1(v.lo) {} // NOLINT: implicit, widening

  explicit operator double() const { return x0 + (x1 + x2); }
  explicit operator DoubleDouble() const {
    const DoubleDouble s = dd::twoSum(x1, x2);
    const DoubleDouble h = dd::twoSum(x0, s.hi);
    return dd::twoSum(h.hi, h.lo + s.lo);
  }
};

namespace td {

// Four parts whose sum is the value, in any order of size, to three that do not overlap (each
// within about an ulp of the one before): three bottom-up passes of two-sums (Ogita, Rump and
// Oishi's VecSum), each exact, the fourth part's rest then added to the third. Why three: one
// pass leaves the value in the lower parts where the upper ones cancel (1 - 1 + 1e-20 gives 0
// on top), and each pass moves a part past such a cancellation up one place. A leading part
// that is not the value would break the products' split into levels (triple_products.cpp:
// m1 x1 in plain double, m2 x1 dropped).
inline TripleDouble renormalize(double a, double b, double c, double e) {
  for (int pass = 0; pass < 3; ++pass) {
    DoubleDouble t = dd::twoSum(c, e);
    e = t.lo;
    t = dd::twoSum(b, t.hi);
    c = t.lo;
    t = dd::twoSum(a, t.hi);
    b = t.lo;
    a = t.hi;
  }
  return {a, b, c + e};
}

} // namespace td

inline TripleDouble operator+(const TripleDouble& a, const TripleDouble& b) {
  const DoubleDouble s0 = dd::twoSum(a.x0, b.x0);
  const DoubleDouble s1 = dd::twoSum(a.x1, b.x1);
  const DoubleDouble s2 = dd::twoSum(a.x2, b.x2);
  const DoubleDouble m = dd::twoSum(s1.hi, s0.lo); // the second level
  const DoubleDouble l = dd::twoSum(s2.hi, s1.lo); // the third level
  const DoubleDouble l2 = dd::twoSum(l.hi, m.lo);
  return td::renormalize(s0.hi, m.hi, l2.hi, (l.lo + l2.lo) + s2.lo);
}

inline TripleDouble operator-(const TripleDouble& a) { return {-a.x0, -a.x1, -a.x2}; }
inline TripleDouble operator-(const TripleDouble& a, const TripleDouble& b) { return a + (-b); }

inline TripleDouble operator*(const TripleDouble& a, const TripleDouble& b) {
  const DoubleDouble p00 = dd::twoProd(a.x0, b.x0);
  const DoubleDouble p01 = dd::twoProd(a.x0, b.x1);
  const DoubleDouble p10 = dd::twoProd(a.x1, b.x0);
  // The second level: p00.lo + p01.hi + p10.hi, exactly as a sum of a double and two errors.
  const DoubleDouble m1 = dd::twoSum(p01.hi, p10.hi);
  const DoubleDouble m2 = dd::twoSum(m1.hi, p00.lo);
  // The third level in double: the two errors above, the products' errors and the cross terms.
  const double third = (m1.lo + m2.lo) + (p01.lo + p10.lo) + (a.x0 * b.x2 + a.x1 * b.x1 + a.x2 * b.x0);
  return td::renormalize(p00.hi, m2.hi, third, 0.0);
}

inline TripleDouble operator/(const TripleDouble& a, const TripleDouble& b) {
  // Long division by the double b.x0: each quotient digit takes ~53 bits off the remainder.
  const double q0 = a.x0 / b.x0;
  TripleDouble r = a - b * TripleDouble(q0);
  const double q1 = r.x0 / b.x0;
  r = r - b * TripleDouble(q1);
  const double q2 = r.x0 / b.x0;
  r = r - b * TripleDouble(q2);
  const double q3 = r.x0 / b.x0;
  return td::renormalize(q0, q1, q2, q3);
}

inline TripleDouble& operator+=(TripleDouble& a, const TripleDouble& b) { return a = a + b; }
inline TripleDouble& operator*=(TripleDouble& a, const TripleDouble& b) { return a = a * b; }

// Triple-doubles as three arrays of one length, one per part (as DoubleDoubles): loops over them
// run over whole vectors of each part.
struct TripleDoubles {
  std::vector<double> x0, x1, x2;
  void resize(std::size_t size) {
    x0.resize(size);
    x1.resize(size);
    x2.resize(size);
  }
  std::size_t size() const { return x0.size(); }
  TripleDouble operator[](std::size_t i) const { return {x0[i], x1[i], x2[i]}; }
  void set(std::size_t i, const TripleDouble& v) {
    x0[i] = v.x0;
    x1[i] = v.x1;
    x2[i] = v.x2;
  }
};

} // namespace sc
