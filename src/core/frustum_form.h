// The frustum form g = f∘L as tensor Bernstein coefficients G (docs/method.md §3).
//
//   F_pqr = f(L(x_p, x_q, x_r))                  at d+1 Chebyshev nodes x_p per axis
//   Ω_pi  = B^d_i(x_p)                           collocation matrix, inverted once per degree
//   G     = F ×1 Ω^-1 ×2 Ω^-1 ×3 Ω^-1            three mode products, 3 (d+1)^4 multiply-adds
// Exact up to rounding for any f of degree <= d, whatever way f is written.
//
// And the pre-evaluated bases of the pixel rays (§4): M_pi = B^d_i(u_p), N_qj = B^d_j(v_q),
// with their derivatives M', N' for normals; per resolution and degree only.
#pragma once

#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/ray_polynomial.h"
#include "core/triple_double.h"

#include <algorithm>
#include <vector>

namespace sc {

struct Collocation {
  int degree = 0;
  std::vector<double> inverse;   // (d+1) x (d+1), row-major: inverse[i (d+1) + p]
  std::vector<double> inverseLo; // low parts: inverse + inverseLo is Ω^-1 in double-double
  double condition = 0.0;        // ||Ω||_inf ||Ω^-1||_inf
  // From kTripleDoubleDegree: Ω^-1 in triple-double (Gauss-Jordan in triple-double; binary128's
  // 113 bits are too few there, below), else empty.
  std::vector<TripleDouble> inverseTriple;
};

// Cached per degree (thread-safe); computed in binary128 (__float128) by Gauss-Jordan with
// partial pivoting, so that even the double-double CPU stage sees an accurate inverse.
const Collocation& collocation(int degree);

// From this degree on, F and G are computed in double-double (core/double_double.h): below it
// plain double is accurate to ~1e-13 and far faster.
inline constexpr int kExtendedPrecisionDegree = 20;
// From this degree on, F and G are computed in triple-double (core/triple_double.h) and G kept
// in double-double. Why: there G's own error ρ from double-double (the samples', Ω^-1's and the
// mode products' rounding, each alone enough) exceeds f near the surface wherever the frustum's
// far corners see f ~ 1e18 (ρ S above |f|), and the float finder leaves the ray to the CPU.
// Why 34: from there it decides more rays at the same cost (the products over vectors and both
// cores); below it double-double's ρ already decides as many, and triple-double costs more
// (docs/benchmarks.md, "High degrees in triple-double, and their normals from the formula").
inline constexpr int kTripleDoubleDegree = 34;

struct FrustumFormTiming {
  double sampleSeconds = 0.0;      // F at the (d+1)^3 nodes
  double coefficientSeconds = 0.0; // G from F
};

class FrustumForm {
public:
  // Samples f (the compiled formula) through L and computes G for degree d. With `extended`
  // (or from kExtendedPrecisionDegree on) F and G are computed in double-double (from
  // kTripleDoubleDegree in triple-double) and G is also kept in double-double
  // (extendedCoefficients): the CPU renderer's redo of uncertain rays.
  void compute(const expr::Tape& formula, const FrustumMap& map, int degree, bool extended = false);

  int degree() const { return m_degree; }
  int size() const { return m_degree + 1; }
  // g_ijk at index (i (d+1) + j) (d+1) + k: i along u, j along v, k along w.
  const std::vector<double>& coefficients() const { return m_g; }
  // G in double-double, same layout; empty unless the last compute() ran in double-double.
  const std::vector<DoubleDouble>& extendedCoefficients() const { return m_gExtended; }
  double coefficient(int i, int j, int k) const { return m_g[static_cast<std::size_t>((i * size() + j) * size() + k)]; }
  // The largest |F| sampled: the scale for relative errors and zero tests.
  double sampleScale() const { return m_sampleScale; }
  double largestCoefficient() const { return m_largest; } // max_ijk |g_ijk|
  const FrustumFormTiming& timing() const { return m_timing; }
  // max|G| / max|F|: O(1) when G is accurate. Rounding noise amplified by Ω^-1 (high degrees,
  // see tests/frustum_form_test.cpp) shows as a large spread; the relative error of the
  // Bernstein form is then about eps · spread.
  double coefficientSpread() const { return m_spread; }
  double estimatedRelativeError() const { return 2.2e-16 * std::max(1.0, m_spread); }
  // The certified paths' bound on the CPU stage's error in the rays it gives, relative to each
  // ray's scale: |Σ_ij B_i(u) B_j(v) δg_ijk| <= ρ rayScale(u, v) for every k (rounding G to the
  // working precision is in the bound's unit). After an extended compute, measured against
  // rays by Bernstein arithmetic (measuredStageError, docs/method.md §8); infinite otherwise.
  // Why extended at every degree: the double stage's error, measured against double-double, is
  // far above any fixed ρ (Chmutov T_12: 6e-9 max|G|).
  double stageError() const { return m_stageError; }
  // A(u, v) = max_k Σ_ij B_i(u) B_j(v) |g_ijk| (G in double), the scale of the ray (u, v).
  double rayScale(double u, double v) const;

  // c_k = Σ_ij B_i(u) B_j(v) g_ijk in double-double (d+1 values): the ray (u, v) from the
  // extended G, O(d^3). Requires an extended compute.
  void extendedRay(double u, double v, DoubleDouble* c) const;

  // g(u, v, w) = Σ g_ijk B_i(u) B_j(v) B_k(w), directly (for tests).
  double evaluate(double u, double v, double w) const;

private:
  void sampleDouble(const expr::Tape& formula, const FrustumMap& map);
  void sampleExtended(const expr::Tape& formula, const FrustumMap& map);
  void coefficientsDouble(const Collocation& omega);
  void coefficientsExtended(const Collocation& omega);
  void sampleTriple(const expr::Tape& formula, const FrustumMap& map);
  void coefficientsTriple(const Collocation& omega);
  double measuredStageError(const expr::Tape& formula, const FrustumMap& map) const;

  // Rays per image axis. Below kExtendedPrecisionDegree the measured ρ stays under 1e-25 (the
  // gallery: 9e-26 at most), 10^9 under double's unit, so a coarse grid, even if it missed the
  // worst ray by a factor of 10^6, would change no decision; from there on ρ matters.
  static constexpr int kStageProbes = 9;
  static constexpr int kStageProbesLowDegree = 3;
  static constexpr double kStageMargin = 16.0; // over the largest relative difference found

  int m_degree = 0;
  double m_sampleScale = 0.0;
  double m_spread = 0.0;
  double m_largest = 0.0;
  std::vector<double> m_g;
  double m_stageError = 0.0;
  std::vector<double> m_samples, m_scratch, m_x, m_y, m_z;
  std::vector<DoubleDouble> m_samplesDD, m_scratchDD, m_gDD, m_xDD, m_yDD, m_zDD, m_gExtended;
  std::vector<TripleDouble> m_xTD, m_yTD, m_zTD, m_fTD;
  TripleDoubles m_samplesTD, m_scratchTD; // F, then G: the mode products work in place
  FrustumFormTiming m_timing;
};

// M (or N): count x (d+1) values B^d_i((p + 0.5) / count) and derivatives, row-major.
struct PixelBasis {
  int count = 0;
  int degree = 0;
  std::vector<double> value;
  std::vector<double> derivative;
  // M_pi again, i-major (value i of pixel p at transposed[i * stride + p]), stride the count
  // rounded up to a multiple of 16 and the rest zeros: pixels in the lanes of SIMD vectors
  // (the CPU renderer's row contraction, render/cpu/batch_root.h).
  std::vector<double> transposed;
  int stride = 0;
  const double* row(int p) const { return value.data() + static_cast<std::size_t>(p) * (degree + 1); }
  const double* derivativeRow(int p) const { return derivative.data() + static_cast<std::size_t>(p) * (degree + 1); }
};

PixelBasis makePixelBasis(int count, int degree);

// L(u, v, w) in double-double, as the extended stage samples it: the ray the frustum form's
// double-double G describes, for rays traced without it (core/ray_polynomial.h).
PointDD extendedFrustumPoint(const FrustumMap& map, double u, double v, double w);

} // namespace sc
