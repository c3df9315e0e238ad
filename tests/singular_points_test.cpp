// The singular points' certified search (core/singular_points.h) on surfaces whose singular
// points are known in closed form: where they are, how many, their kind; the critical points
// of f off the surface are not singular points; a cusp and a curve of singular points are
// reported as the boxes the search could not settle, never dropped.
#include "core/expr/polynomial.h"
#include "core/singular_points.h"

#include <glm/geometric.hpp>

#include <gtest/gtest.h>

#include <string>

namespace sc {
namespace {

SingularSearch searched(const std::string& formula, double r, int depth = 12) {
  const expr::BoundFormula f = expr::compileFormula(formula, {}, expr::kBatchExpansionBudget);
  const expr::ExpansionResult e = expr::expandDegree(f.folded, expr::kBatchExpansionBudget);
  SingularOptions o;
  o.leastDepth = depth;
  // Off the symmetry planes, as `surfcast singular` places its box.
  return findSingularPoints(e.terms, f.degree, glm::dvec3(-1.0123 * r), glm::dvec3(1.0371 * r), o);
}

TEST(SingularPoints, CayleysCubicHasItsFourNodesProvenTo1e12) {
  const SingularSearch s = searched("x^2+y^2+z^2+2*x*y*z-1", 3.479);
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_TRUE(s.undecided.empty());
  for (const SingularPoint& p : s.points) {
    // The nodes are (1, 1, -1) and its images under the sign changes of two coordinates.
    const glm::dvec3 a = glm::abs(p.position);
    EXPECT_NEAR(a.x, 1.0, 1e-12);
    EXPECT_NEAR(a.y, 1.0, 1e-12);
    EXPECT_NEAR(a.z, 1.0, 1e-12);
    EXPECT_LT(p.position.x * p.position.y * p.position.z, 0.0);
    EXPECT_EQ(p.kind, SingularKind::Node);
    EXPECT_LE(p.fBound, 1e-9);
    // The box that proves it holds it and is at most 1e-12 of the search box wide (here 7.1).
    EXPECT_TRUE(glm::all(glm::lessThan(p.boxLow, p.position)) && glm::all(glm::lessThan(p.position, p.boxHigh)));
    EXPECT_LE(p.boxHigh.x - p.boxLow.x, 2e-11);
  }
}

TEST(SingularPoints, KummersQuarticHasSixteenAndRealsurfsIsNearby) {
  // The gallery's Kummer quartic (08-kummer-quartic.toml at a = 0.5): 16 real nodes.
  const SingularSearch s = searched("(x^2+y^2+z^2-1*(0.5+2*0.5)^2)^2-1*(3.0*((0.5+2*0.5)^2)-1*1.0)/(3.0-1*((0.5+2*0.5)^2))"
                                    "*(1-1*z-1*sqrt(2)*x)*(1-1*z+sqrt(2)*x)*(1+z+sqrt(2)*y)*(1+z-1*sqrt(2)*y)",
                                    1.995);
  EXPECT_EQ(s.points.size(), 16u);
  EXPECT_TRUE(s.undecided.empty());
  for (const SingularPoint& p : s.points) EXPECT_EQ(p.kind, SingularKind::Node);
  // realsurf's Kummer surface (09-kummer-realsurf.toml) writes sqrt(3) as 1.7320508: f is about
  // 1e-7 at its 16 critical points, so it has no singular point; they are near-singular.
  const SingularSearch r = searched("-x^4-y^4-z^4+4*(x^2+y^2*z^2+y^2+x^2*z^2+z^2+y^2*x^2)-12*1.7320508*x*y*z-1", 4.0);
  EXPECT_TRUE(r.points.empty());
  EXPECT_EQ(r.nearSingular.size(), 16u);
  for (const SingularPoint& p : r.nearSingular) EXPECT_FALSE(p.onSurface);
}

TEST(SingularPoints, KindsAndCriticalPointsOffTheSurface) {
  // x^2 + y^2 + z^2: the origin, an isolated real point (signature (3, 0)).
  const SingularSearch isolated = searched("x^2+y^2+z^2", 1.0);
  ASSERT_EQ(isolated.points.size(), 1u);
  EXPECT_EQ(isolated.points[0].kind, SingularKind::Isolated);
  EXPECT_LE(glm::length(isolated.points[0].position), 1e-12);
  // x^2 + y^2 - z^2 + x^3: a node at the origin, and a critical point of f at (-2/3, 0, 0)
  // where f = 4/27: not on the surface, so not a singular point (it was listed once).
  const SingularSearch cone = searched("x^2+y^2-z^2+x^3", 1.0);
  ASSERT_EQ(cone.points.size(), 1u);
  EXPECT_EQ(cone.points[0].kind, SingularKind::Node);
  EXPECT_LE(glm::length(cone.points[0].position), 1e-12);
}

TEST(SingularPoints, ACuspAndACurveAreReportedNotDropped) {
  // x^2 + y^2 + z^3: a cusp at the origin (Hessian of rank 2), which Krawczyk cannot prove.
  const SingularSearch cusp = searched("x^2+y^2+z^3", 1.0);
  EXPECT_TRUE(cusp.points.empty());
  ASSERT_EQ(cusp.undecided.size(), 1u);
  EXPECT_FALSE(cusp.undecided[0].curve);
  // Classified by the Hessian's rank at its point (2), and located to double's precision.
  EXPECT_EQ(cusp.undecided[0].kind, SingularKind::Cusp);
  EXPECT_LE(glm::length(cusp.undecided[0].point), 1e-12);
  EXPECT_LE(cusp.undecided[0].fBound, 1e-9);
  // x^2 y - y^3 + z^2: a D4 point at the origin (rank 1).
  const SingularSearch d4 = searched("x^2*y-y^3+z^2", 1.0);
  EXPECT_TRUE(d4.points.empty());
  ASSERT_EQ(d4.undecided.size(), 1u);
  EXPECT_EQ(d4.undecided[0].kind, SingularKind::Degenerate);
  EXPECT_LE(glm::length(d4.undecided[0].point), 1e-12);
  EXPECT_TRUE(glm::all(glm::lessThanEqual(cusp.undecided[0].low, glm::dvec3(0.0))) &&
              glm::all(glm::greaterThanEqual(cusp.undecided[0].high, glm::dvec3(0.0))));
  // Steiner's Roman surface: its three double lines (the axes) as one curve of boxes through
  // the origin, spanning the box.
  const SingularSearch roman = searched("x^2*y^2+y^2*z^2+z^2*x^2-2*x*y*z", 1.5, 9);
  EXPECT_TRUE(roman.points.empty());
  ASSERT_EQ(roman.undecided.size(), 1u);
  EXPECT_TRUE(roman.undecided[0].curve);
  EXPECT_LT(roman.undecided[0].low.x, -1.4);
  EXPECT_GT(roman.undecided[0].high.x, 1.4);
}

} // namespace
} // namespace sc
