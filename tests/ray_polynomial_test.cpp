// core/ray_polynomial.h against exact rationals (support/exact_oracle.h): its rigorous bound
// holds, and it is small where the frustum form's error is not; the gradient through the tape;
// and the frustum form's measured stage error (FrustumForm::stageError) above the error of
// every ray of an image, measured against the ray polynomial.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/frustum_form.h"
#include "core/ray_polynomial.h"
#include "core/scene.h"
#include "support/chebyshev.h"
#include "support/exact_oracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace sc {
namespace {

using test::chmutov;

std::vector<std::string> formulas() {
  std::vector<std::string> out = {
      "x^2+y^2+z^2-1",
      "(x^2+y^2)^3-4*x^2*y^2*(z^2+1)",       // Eistüte: singular along the z axis
      "-(x-1)*(y+2)*(z-0.5)/3+x*y*z/7-1e-3", // negation, division by constants, a tiny term
      "4*(1.618034^2*x^2-y^2)*(1.618034^2*y^2-z^2)*(1.618034^2*z^2-x^2)-4.236068*(x^2+y^2+z^2-1)^2",
  };
  for (int d : {3, 8, 12, 20, 28, 36, 40}) out.push_back(compactTestFormula(d));
  for (int d : {12, 24, 40}) out.push_back(chmutov(d));
  return out;
}

TEST(RayPolynomial, BoundHoldsAgainstExactRationals) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-1.3, 1.3);
  double worstRatio = 0.0;
  for (const std::string& f : formulas()) {
    const expr::BoundFormula bound = expr::compileFormula(f, {});
    const expr::Tape tape(bound.folded);
    RayPolynomialBuilder builder(tape);
    double worstBound = 0.0;
    for (int ray = 0; ray < 12; ++ray) {
      const glm::dvec3 a(coord(rng), coord(rng), coord(rng)), b(coord(rng), coord(rng), coord(rng));
      const RayPolynomial r = builder.build({a.x, a.y, a.z}, {b.x, b.y, b.z});
      ASSERT_EQ(r.degree, bound.syntacticDegree) << f;
      const std::vector<DoubleDouble> c(r.c.begin(), r.c.begin() + r.degree + 1);
      const double distance = test::ExactOracle::bernsteinDistance(bound.folded, a, b, c);
      EXPECT_LE(distance, r.bound) << f << " ray " << ray;
      worstRatio = std::max(worstRatio, r.bound > 0.0 ? distance / r.bound : 0.0);
      worstBound = std::max(worstBound, r.bound);
    }
    std::printf("degree %2d: largest bound %.2e  (%.60s)\n", bound.degree, worstBound, f.c_str());
    // Useful, not just true: far below the values that decide roots (T_40 is ~1 inside the
    // cube and 5e12 at its corners), at every degree.
    EXPECT_LT(worstBound, 1e-8) << f;
  }
  std::printf("largest error / bound: %.3g\n", worstRatio);
}

TEST(RayPolynomial, GradientThroughTheTape) {
  const expr::Tape tape(expr::compileFormula("x*y*z+x^3-2*z^2/5", {}).folded);
  const DoubleDouble p[3] = {DoubleDouble(0.3), DoubleDouble(-1.25), DoubleDouble(0.7)};
  DoubleDouble value, g[3];
  tape.evaluateWithGradient(p, value, g);
  const double x = 0.3, y = -1.25, z = 0.7;
  EXPECT_NEAR(static_cast<double>(value), x * y * z + x * x * x - 2 * z * z / 5, 1e-15);
  EXPECT_NEAR(static_cast<double>(g[0]), y * z + 3 * x * x, 1e-15);
  EXPECT_NEAR(static_cast<double>(g[1]), x * z, 1e-15);
  EXPECT_NEAR(static_cast<double>(g[2]), x * y - 4 * z / 5, 1e-15);
}

// The stage error the certified paths are given (relative to each ray's scale) bounds every
// ray's, not just the probes': each ray of a 16 x 16 image from the extended G against its ray
// polynomial on w ∈ [0, 1].
TEST(FrustumForm, MeasuredStageErrorBoundsEveryRay) {
  ClipVolume clip;
  clip.radius = 1.3;
  Camera camera;
  camera.eye = {1.54, 1.12, 3.49};
  camera.fovYDegrees = 40.0;
  const FrustumMap map(camera, clip, 1.0);
  constexpr int kRays = 16;
  for (const std::string& f : {compactTestFormula(6), compactTestFormula(20), compactTestFormula(40), chmutov(12),
                               chmutov(24), chmutov(32), chmutov(40)}) {
    const expr::BoundFormula bound = expr::compileFormula(f, {});
    const expr::Tape tape(bound.folded);
    FrustumForm form;
    form.compute(tape, map, bound.degree, true);
    RayPolynomialBuilder builder(tape);
    double worst = 0.0;
    std::vector<DoubleDouble> c(static_cast<std::size_t>(bound.degree) + 1);
    for (int q = 0; q < kRays; ++q)
      for (int p = 0; p < kRays; ++p) {
        const double u = (p + 0.5) / kRays, v = (q + 0.5) / kRays;
        form.extendedRay(u, v, c.data());
        const RayPolynomial r =
            builder.build(extendedFrustumPoint(map, u, v, 0.0), extendedFrustumPoint(map, u, v, 1.0));
        ASSERT_EQ(r.degree, bound.degree);
        double difference = 0.0;
        for (int k = 0; k <= r.degree; ++k)
          difference = std::max(difference, std::fabs(static_cast<double>(c[static_cast<std::size_t>(k)] -
                                                                          r.c[static_cast<std::size_t>(k)])));
        // The exact ray is known to r.bound: the error shown is at least this large.
        worst = std::max(worst, std::max(0.0, difference - r.bound) / form.rayScale(u, v));
      }
    std::printf("degree %2d: stage error %.2e of the ray's scale, largest ray error %.2e (%.2f of it)\n", bound.degree,
                form.stageError(), worst, worst / form.stageError());
    EXPECT_LE(worst, form.stageError()) << f;
  }
}

} // namespace
} // namespace sc
