// G reproduces f∘L: for random polynomials of every degree 1..40, the tensor Bernstein form
// from G equals f(L(u,v,w)) at random points of the unit cube, up to rounding.
//
// The documented bound: relative error (to max|F|) <= kBound = 1e-12 at every degree.
// Why it holds: G = F ×1 Ω^-1 ×2 Ω^-1 ×3 Ω^-1, and Ω^-1 has norm ~cond(Ω) ~ 2^d (printed).
// Rounding noise in F or in the mode products reaches G amplified by up to ~cond(Ω)^3; once G
// is stored in double that noise no longer cancels when G is evaluated. In plain double this
// gave (same seed) <= 2e-15 to d = 12, 1e-13 at d = 18, 5e-11 at d = 30, 3e-2 at d = 40. From
// kExtendedPrecisionDegree (20) on, F, L and the mode products run in double-double with
// Ω^-1 from binary128 (from kTripleDoubleDegree, 34, all in triple-double), and the error stays
// ~1e-15 up to d = 40. "spread" = max|G| / max|F|
// stays O(1) when G is clean: a large spread is the signature of amplified noise.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/frustum_form.h"
#include "core/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace sc {
namespace {

// Π_{m<d} (a x + b y + c z + e) + Π_{m<d-1} (...) + k: exact degree d, dense in monomials.
std::string randomPolynomial(int d, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  const auto product = [&](int n) {
    for (int m = 0; m < n; ++m)
      s << (m ? "*" : "") << "(" << u(rng) << "*x+" << u(rng) << "*y+" << u(rng) << "*z+" << 1.2 * u(rng) << ")";
  };
  product(d);
  if (d > 1) {
    s << "+";
    product(d - 1);
  }
  s << "+" << u(rng);
  return s.str();
}

constexpr double kBound = 1e-12;
double errorBound(int) { return kBound; }

TEST(FrustumForm, ReproducesRandomPolynomialsOfEveryDegree) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ClipVolume clip;
  clip.radius = 1.3;
  const Camera cam = defaultCamera(clip);
  const FrustumMap map(cam, clip, 1.25);
  std::printf("%6s %14s %14s %14s %14s\n", "degree", "cond(Omega)", "worst rel err", "bound", "spread");
  for (int d = 1; d <= expr::kMaxDegree; ++d) {
    double worst = 0.0, spread = 0.0;
    for (int trial = 0; trial < 3; ++trial) {
      const expr::BoundFormula b = expr::compileFormula(randomPolynomial(d, rng), {});
      ASSERT_EQ(b.degree, d);
      const expr::Tape tape(b.folded);
      FrustumForm form;
      form.compute(tape, map, d);
      for (double g : form.coefficients()) spread = std::max(spread, std::fabs(g) / form.sampleScale());
      for (int i = 0; i < 60; ++i) {
        const double u = unit(rng), v = unit(rng), w = unit(rng);
        const glm::dvec3 p = map.worldFromFrustum(u, v, w);
        const double exact = tape.evaluate(p.x, p.y, p.z);
        worst = std::max(worst, std::fabs(form.evaluate(u, v, w) - exact) / form.sampleScale());
      }
    }
    std::printf("%6d %14.3e %14.3e %14.3e %14.3e\n", d, collocation(d).condition, worst, errorBound(d), spread);
    EXPECT_LE(worst, errorBound(d)) << "degree " << d;
  }
}

TEST(FrustumForm, ExactForLowerDegreesToo) {
  // A quadric sampled as if it were degree 5: the extra coefficients must represent it exactly.
  const expr::BoundFormula b = expr::compileFormula("x^2+y^2+z^2-1", {});
  const expr::Tape tape(b.folded);
  ClipVolume clip;
  const FrustumMap map(defaultCamera(clip), clip, 1.0);
  FrustumForm form;
  form.compute(tape, map, 5);
  const glm::dvec3 p = map.worldFromFrustum(0.3, 0.4, 0.5);
  EXPECT_NEAR(form.evaluate(0.3, 0.4, 0.5), tape.evaluate(p.x, p.y, p.z), 1e-13);
}

// The view of the compact formula at degree 40 a third of a turn round (bench --sweep 40,
// --frames 3): the frustum's far corners lie along an axis, x^40 there is ~1e18, and G in
// double-double carried ρ = 4.5e-13 of the rays' scale, 41.6% of its rays left to the CPU (with
// kTripleDoubleDegree above 40 this test fails so). In triple-double ρ is ~2.5e-27: the stage's
// error then lies far below f near the surface for every ray (1e-20 leaves a factor 10^6 to the
// degree-36 views, 2.8e-21 at most in FrustumForm.MeasuredStageErrorBoundsEveryRay).
TEST(FrustumForm, HighDegreesKeepGsErrorFarBelowTheSurfaceWhereTheFarCornersAreHuge) {
  const Scene scene = compactTestScene(40);
  const FrustumMap map(turnedAboutUp(scene.effectiveCamera(), 1.0 / 3.0), scene.clip, 1.0);
  const expr::BoundFormula b = expr::compileFormula(scene.formula, {});
  const expr::Tape tape(b.folded);
  FrustumForm form;
  form.compute(tape, map, b.degree, true);
  std::printf("degree 40, far corners along an axis: max|G| %.3g, stage error %.3g\n", form.largestCoefficient(),
              form.stageError());
  EXPECT_GE(form.largestCoefficient(), 1e18); // the hard view, as in the bench
  EXPECT_LE(form.stageError(), 1e-20);
}

TEST(PixelBasis, RowsAreBernsteinAtPixelCenters) {
  const PixelBasis m = makePixelBasis(4, 3);
  ASSERT_EQ(m.value.size(), 16u);
  // u_0 = 0.125: B^3_0 = 0.875^3.
  EXPECT_NEAR(m.row(0)[0], 0.875 * 0.875 * 0.875, 1e-15);
  EXPECT_NEAR(m.derivativeRow(0)[0], -3 * 0.875 * 0.875, 1e-15);
}

} // namespace
} // namespace sc
