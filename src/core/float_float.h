// Float-float arithmetic: a value as the unevaluated sum hi + lo of two floats, ~48 bits.
// CPU twin of shaders/lib/float_float.glsl (same algorithms, same steps), used by the
// certified float path's repair pass on GPUs without fp64 (or with slow fp64).
//
// Algorithms (Joldes, Muller, Popescu, "Tight and rigorous error bounds for basic building
// blocks of double-word arithmetic", ACM TOMS 2017), u = 2^-24:
//   twoSum (Knuth, 6 flops): s + e = a + b exactly;
//   twoProd (1 fma): p + e = a * b exactly;
//   add  (AccurateDWPlusDW): relative error <= 3u^2 + 13u^3;
//   mul  (DWTimesDW3 with fma): relative error <= 4u^2;
//   mulF (DWTimesFP3): relative error <= 2u^2.
// kFloatFloatUnit = 16 u^2 bounds one multiply-add (mul then add: <= 7u^2 + O(u^3)) with a
// margin of 2, which is the unit the certified bounds (core/certified_root.h) use.
#pragma once

#include <cmath>

namespace sc {

inline constexpr double kFloatUnit = 0x1p-24;
inline constexpr double kFloatFloatUnit = 16.0 * 0x1p-48;

struct FloatFloat {
  float hi = 0.0f;
  float lo = 0.0f;

  constexpr FloatFloat() = default;
  constexpr FloatFloat(float h, float l) : hi(h), lo(l) {}
  // From a double: its nearest float and the float nearest the rest (~48 of its 53 bits).
  static FloatFloat fromDouble(double v) {
    const float h = static_cast<float>(v);
    return {h, static_cast<float>(v - static_cast<double>(h))};
  }
  explicit operator double() const { return static_cast<double>(hi) + static_cast<double>(lo); }
};

namespace ff {

inline FloatFloat twoSum(float a, float b) {
  const float s = a + b;
  const float bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

inline FloatFloat fastTwoSum(float a, float b) { // |a| >= |b|
  const float s = a + b;
  return {s, b - (s - a)};
}

inline FloatFloat twoProd(float a, float b) {
  const float p = a * b;
  return {p, std::fma(a, b, -p)};
}

} // namespace ff

inline FloatFloat operator+(FloatFloat x, FloatFloat y) {
  const FloatFloat s = ff::twoSum(x.hi, y.hi);
  const FloatFloat t = ff::twoSum(x.lo, y.lo);
  const FloatFloat v = ff::fastTwoSum(s.hi, s.lo + t.hi);
  return ff::fastTwoSum(v.hi, t.lo + v.lo);
}

inline FloatFloat operator-(FloatFloat x) { return {-x.hi, -x.lo}; }
inline FloatFloat operator-(FloatFloat x, FloatFloat y) { return x + (-y); }

inline FloatFloat operator*(FloatFloat x, FloatFloat y) {
  const FloatFloat c = ff::twoProd(x.hi, y.hi);
  const float t = std::fma(x.lo, y.lo, x.hi * y.lo); // DWTimesDW3: tl0 = xl yl, tl1 = xh yl + tl0
  const float cl = std::fma(x.lo, y.hi, t) + c.lo;
  return ff::fastTwoSum(c.hi, cl);
}

inline FloatFloat operator*(FloatFloat x, float f) {
  const FloatFloat c = ff::twoProd(x.hi, f);
  return ff::fastTwoSum(c.hi, std::fma(x.lo, f, c.lo));
}

inline FloatFloat& operator+=(FloatFloat& a, FloatFloat b) { return a = a + b; }
inline bool operator<(FloatFloat a, FloatFloat b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }
inline bool operator>(FloatFloat a, FloatFloat b) { return b < a; }

} // namespace sc
