// Double-double arithmetic: a value as an unevaluated sum hi + lo of two doubles, ~106 bits.
//
// Why: the frustum form's G comes from samples F through Ω^-1 along three axes, and Ω^-1 of
// degree d has norm ~2^d. Rounding noise of relative size eps in F (or in any intermediate)
// reaches G amplified by up to ~cond(Ω)^3 and, once G is rounded to double, no longer cancels
// when G is evaluated (tests/frustum_form_test.cpp measures it: 3e-2 relative error at
// d = 40 in plain double). Carrying F and the mode products in double-double pushes that
// noise ~2^53 lower, so G is accurate to double precision up to the degree limit.
// Algorithms: Dekker/Knuth two-sum and an FMA two-product (Hida, Li, Bailey, "QD" 2001).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace sc {

struct DoubleDouble {
  double hi = 0.0;
  double lo = 0.0;

  constexpr DoubleDouble() = default;
  constexpr DoubleDouble(double v) : hi(v), lo(0.0) {} // NOLINT: implicit, like a widening
  constexpr DoubleDouble(double h, double l) : hi(h), lo(l) {}

  explicit operator double() const { return hi + lo; }
};

namespace dd {

// s + e = a + b exactly.
inline DoubleDouble twoSum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

inline DoubleDouble quickTwoSum(double a, double b) {
  const double s = a + b;
  return {s, b - (s - a)};
}

// p + e = a * b exactly: with a hardware FMA, which recovers the product's rounding error;
// without one at compile time (the default x86-64 baseline), Dekker's product on Veltkamp
// halves, since std::fma is then a call into libm (it was a third of the CPU renderer's time at
// degree 40). Exact while |a|, |b| < 2^996.
inline DoubleDouble twoProd(double a, double b) {
  const double p = a * b;
#ifdef __FMA__
  return {p, std::fma(a, b, -p)};
#else
  constexpr double kSplit = 134217729.0; // 2^27 + 1
  const double ca = kSplit * a, cb = kSplit * b;
  const double aHi = ca - (ca - a), aLo = a - aHi;
  const double bHi = cb - (cb - b), bLo = b - bHi;
  return {p, ((aHi * bHi - p) + aHi * bLo + aLo * bHi) + aLo * bLo};
#endif
}

} // namespace dd

inline DoubleDouble operator+(DoubleDouble a, DoubleDouble b) {
  DoubleDouble s = dd::twoSum(a.hi, b.hi);
  const DoubleDouble t = dd::twoSum(a.lo, b.lo);
  s.lo += t.hi;
  s = dd::quickTwoSum(s.hi, s.lo);
  s.lo += t.lo;
  return dd::quickTwoSum(s.hi, s.lo);
}

inline DoubleDouble operator-(DoubleDouble a) { return {-a.hi, -a.lo}; }
inline DoubleDouble operator-(DoubleDouble a, DoubleDouble b) { return a + (-b); }

inline DoubleDouble operator*(DoubleDouble a, DoubleDouble b) {
  DoubleDouble p = dd::twoProd(a.hi, b.hi);
  p.lo += a.hi * b.lo + a.lo * b.hi;
  return dd::quickTwoSum(p.hi, p.lo);
}

inline DoubleDouble operator/(DoubleDouble a, DoubleDouble b) {
  // One Newton correction of the double quotient: q1 + (a - q1 b) / b.
  const double q1 = a.hi / b.hi;
  const DoubleDouble r = a - b * DoubleDouble(q1);
  const double q2 = r.hi / b.hi;
  const DoubleDouble r2 = r - b * DoubleDouble(q2);
  const double q3 = r2.hi / b.hi;
  return DoubleDouble(dd::quickTwoSum(q1, q2)) + DoubleDouble(q3);
}

inline DoubleDouble& operator+=(DoubleDouble& a, DoubleDouble b) { return a = a + b; }
inline DoubleDouble& operator*=(DoubleDouble& a, DoubleDouble b) { return a = a * b; }

// Double-doubles as two arrays of one length, the high parts and the low parts: the chain of
// splits and the contraction then run over whole AVX2 vectors of each, where an array of
// {hi, lo} pairs took shuffles to part them.
struct DoubleDoubles {
  std::vector<double> hi, lo;
  void assign(std::size_t size) { // zeros
    hi.assign(size, 0.0);
    lo.assign(size, 0.0);
  }
  std::size_t size() const { return hi.size(); }
  bool empty() const { return hi.empty(); }
  DoubleDouble operator[](std::size_t i) const { return {hi[i], lo[i]}; }
  void set(std::size_t i, const DoubleDouble& v) {
    hi[i] = v.hi;
    lo[i] = v.lo;
  }
};

} // namespace sc
