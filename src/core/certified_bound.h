// The bounds the certified first root carries (core/certified_root.h): the working types'
// unit roundoffs, the two kinds of bound (one for all coefficients, one per coefficient) with
// their updates through a de Casteljau split and an evaluation, and the split they follow.
#pragma once

#include "core/bernstein.h"
#include "core/double_double.h"
#include "core/float_float.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sc {

// Per working type: its unit roundoff for one multiply-add, and the conversions the finder uses.
template <class Real> struct WorkingPrecision;
template <> struct WorkingPrecision<float> {
  static constexpr double unit = kFloatUnit;
  static double value(float v) { return v; }
  static float fromParam(double t) { return static_cast<float>(t); }
  static float oneMinus(double t) { return 1.0f - static_cast<float>(t); }
  static float param(double t) { return static_cast<float>(t); } // split points are floats
};
template <> struct WorkingPrecision<double> {
  static constexpr double unit = 0x1p-53;
  static double value(double v) { return v; }
  static double fromParam(double t) { return t; }
  static double oneMinus(double t) { return 1.0 - t; }
  static double param(double t) { return t; }
};
template <> struct WorkingPrecision<FloatFloat> {
  static constexpr double unit = kFloatFloatUnit;
  static double value(FloatFloat v) { return static_cast<double>(v); }
  static FloatFloat fromParam(double t) { return {static_cast<float>(t), 0.0f}; }
  static FloatFloat oneMinus(double t) { return ff::twoSum(1.0f, -static_cast<float>(t)); } // exact
  static double param(double t) { return static_cast<float>(t); }
};
template <> struct WorkingPrecision<DoubleDouble> {
  static constexpr double unit = 16.0 * 0x1p-106;
  static double value(DoubleDouble v) { return static_cast<double>(v); }
  static DoubleDouble fromParam(double t) { return DoubleDouble(t); }
  static DoubleDouble oneMinus(double t) { return dd::twoSum(1.0, -t); } // exact
  static double param(double t) { return t; }
};

// The units of a ray's start bound on the GPU: E_k = contraction a_k + stage s, a_k the
// contraction of the ray's |G| weights and s its scale. Two kinds: from the banded columns
// (core/column_bands.h, bandBoundUnits) and from G itself (contractedBoundUnits).
struct BoundUnits {
  double contraction = 0.0, stage = 0.0;
};

// From G itself (lib/contract.glsl's boundContract: certified double, composite.frag,
// nearest.frag): E_k = contraction a_k + stage max_k a_k, a_k = Σ_j N_qj B_pjk, B_pjk = Σ_i M_pi
// |g_ijk| rounded up to float. contraction = (2d + 12) u (1 + 1e-5): the contraction's two sums
// of d + 1 terms and the inputs' rounding (γ_{2d+5}, rounded up), 1e-5 for the float rounding of
// B and of the sum over j ((d + 1) 2^-24 <= 2.5e-6); stage = ρ (1 + 1e-5), G's own error
// relative to the ray's scale, which max_k a_k bounds. tests/certified_root_test.cpp checks both
// on a float contraction of a G carrying an error of ρ.
inline BoundUnits contractedBoundUnits(int degree, double unit, double stageError) {
  return {(2.0 * degree + 12.0) * unit * (1.0 + 1e-5), stageError * (1.0 + 1e-5)};
}

namespace certified {

inline int sign(double v, double bound) { return v > bound ? 1 : (v < -bound ? -1 : 0); }

template <class Real> [[gnu::always_inline]] inline double maxAbs(const Real* c, int d) {
  double m = 0.0;
  for (int k = 0; k <= d; ++k) m = std::max(m, std::fabs(WorkingPrecision<Real>::value(c[k])));
  return m;
}

// E after one de Casteljau split of coefficients bounded by maxAbs (see the header comment).
inline double splitBound(double e, int d, double unit, double maxAbsC) {
  return e * (1.0 + 2.0 * d * unit) + 4.0 * d * unit * maxAbsC;
}

// The bound on r(t) computed by evaluateBernstein (Volk–Schumaker) from coefficients within e of
// the exact ones: Σ B_k(t) E + the scheme's own rounding. Term k passes through at most 4d + 2
// roundings (t^k, C(d, k) and its reciprocals, the product, d − k multiplications by s = 1 − t
// with s's own rounding, and the additions), each of relative u, so 6 d u Σ|c_k| B_k(t) bounds it
// with a margin; the (1 + 2du) E is the split's, kept so that the two updates are alike
// (GLSL twin: evaluationBound).
inline double evaluationBound(double e, int d, double unit, double maxAbsC) {
  return e * (1.0 + 2.0 * d * unit) + 6.0 * d * unit * maxAbsC;
}

// In place: c becomes the part on [t, 1], left the part on [0, t]. The GLSL twin's order
// (lib/bernstein.glsl's deCasteljauSplit, which writes both parts out).
template <class Real> [[gnu::always_inline]] inline void deCasteljauSplit(Real* c, int d, double t, Real* left) {
  using P = WorkingPrecision<Real>;
  const Real tr = P::fromParam(t), s = P::oneMinus(t);
  left[0] = c[0];
  for (int level = 1; level <= d; ++level) {
    for (int i = 0; i <= d - level; ++i) c[i] = s * c[i] + tr * c[i + 1];
    left[level] = c[0];
  }
}

// The bound the finder carries, in two kinds with one interface (`at(k)`: the bound on
// coefficient k; `split`: the parts' bounds after a de Casteljau split of c at t, computed
// before c is split; `evaluation`: the bound on r(t) computed by evaluateBernstein).
//
// UniformBound: one E for all coefficients (the CPU renderer's double path, cheapest):
//   E' = E (1 + 2 d u) + 4 d u max|c|.
// LocalBound: one E_k per coefficient (the shaders' float path, shaders/lib/certified_root.glsl).
//   A de Casteljau level s a + t b rounds by at most 2 u (s|a| + t|b|) beside the weights'
//   rounding, and the later levels carry each level's values to coefficient k by the same
//   convex weights as the absolute triangle, so
//   E'_k = split((1 + 2 d u) E + 4 d u |c|)_k:   one more split, of a non-negative array.
//   Where a ray's coefficients span decades (the frustum's far end grows like depth^d), the
//   coefficients near the surface keep the small bound of their own size, not max|c|'s.
template <class Real> struct UniformBound {
  // Isolation by certain signs only (the CPU's double path, twinned lane by lane in
  // render/cpu/batch_root.cpp; in double a coefficient within E of zero is rare).
  static constexpr bool kIsolatedBySigns = false;
  double e = 0.0;
  double at(int) const { return e; }
  bool finite() const { return std::isfinite(e); }
  void split(const Real* c, int d, double, UniformBound& left, UniformBound& right) const {
    left.e = right.e = splitBound(e, d, WorkingPrecision<Real>::unit, maxAbs(c, d));
  }
  double evaluation(const Real* c, int d, double) const {
    return evaluationBound(e, d, WorkingPrecision<Real>::unit, maxAbs(c, d));
  }
};

template <class Real, int N> struct LocalBound {
  static constexpr bool kIsolatedBySigns = true; // isolation by isolatedBySigns
  std::array<double, N> e{};
  double at(int k) const { return e[static_cast<std::size_t>(k)]; }
  bool finite() const {
    for (double v : e)
      if (!std::isfinite(v)) return false;
    return true;
  }
  // (1 + 2 d u) E + r d u |c| (r = 4: a split, 6: an evaluation), with the bound's own rounding
  // in double (relative (2d + 8) 2^-53).
  std::array<double, N> carried(const Real* c, int d, double r) const {
    constexpr double u = WorkingPrecision<Real>::unit;
    const double margin = 1.0 + (2.0 * d + 8.0) * 0x1p-53;
    std::array<double, N> f{};
    for (int k = 0; k <= d; ++k)
      f[static_cast<std::size_t>(k)] = (e[static_cast<std::size_t>(k)] * (1.0 + 2.0 * d * u) +
                                        r * d * u * std::fabs(WorkingPrecision<Real>::value(c[k]))) *
                                       margin;
    return f;
  }
  void split(const Real* c, int d, double t, LocalBound& left, LocalBound& right) const {
    right.e = carried(c, d, 4.0);
    certified::deCasteljauSplit(right.e.data(), d, t, left.e.data()); // in double: the bounds are doubles
  }
  // Σ B_k(t) f_k by evaluateBernstein in double, its rounding ((4d + 2) 2^-53 of a non-negative
  // sum) within the margin (6d + 8) 2^-53.
  double evaluation(const Real* c, int d, double t) const {
    const std::array<double, N> f = carried(c, d, 6.0);
    return evaluateBernstein(f.data(), d, t) * (1.0 + (6.0 * d + 8.0) * 0x1p-53);
  }
};

} // namespace certified
} // namespace sc
