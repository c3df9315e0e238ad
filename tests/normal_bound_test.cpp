// core/normal_bound.h: a normal it certifies is within kCertainNormalAngle of every gradient
// the error bounds allow, and one the errors could turn further is not certified.
#include "core/normal_bound.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sc {
namespace {

// A zoomed-in frustum's Jacobian: columns 1e-8 across (u, v) and 7 deep (w), slightly skewed.
glm::dmat3 zoomedJacobian() {
  return glm::dmat3(glm::dvec3(2e-8, 0.0, 1e-10), glm::dvec3(0.0, -2e-8, 3e-10), glm::dvec3(0.3, 0.2, 7.0));
}

double angle(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::min(1.0, glm::dot(glm::normalize(a), glm::normalize(b))));
}

TEST(NormalBound, CertifiedNormalsStayWithinTheAngleForEveryAllowedError) {
  const glm::dmat3 j = zoomedJacobian();
  const glm::dmat3 toWorld = glm::inverse(glm::transpose(j));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int certified = 0, refused = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const glm::dvec3 grad(unit(rng), unit(rng), unit(rng)); // ∇f
    const glm::dvec3 g = glm::transpose(j) * grad;           // ∇g
    const double scale = 0.1 * std::pow(10.0, -4.0 * (trial % 8) / 7.0); // 1e-1 .. 1e-5 of each component
    const glm::dvec3 error = scale * glm::dvec3(std::fabs(g.x), std::fabs(g.y), std::fabs(g.z)) +
                             glm::dvec3(1e-12 * scale);
    const bool full = normalCertain(j, g, error), withoutU = normalCertainWithoutU(j, g, error);
    EXPECT_TRUE(full || !withoutU) << "without ∂g/∂u the test can only be stricter";
    certified += full;
    refused += !full;
    if (!full) continue;
    for (int k = 0; k < 8; ++k) { // the worst corners of the error box, and random points in it
      const glm::dvec3 s = k < 4 ? glm::dvec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, 1) : glm::dvec3(unit(rng), unit(rng), unit(rng));
      const glm::dvec3 exact = toWorld * (g + s * error);
      EXPECT_LE(angle(toWorld * g, exact), kCertainNormalAngle) << trial;
    }
  }
  EXPECT_GT(certified, 500);
  EXPECT_GT(refused, 500);
}

TEST(NormalBound, ANormalTheErrorsCanTurnIsNotCertified) {
  const glm::dmat3 j = zoomedJacobian();
  const glm::dvec3 g = glm::transpose(j) * glm::dvec3(1.0, 0.5, -0.2);
  // Errors of a tenth of each component can turn the normal by more than 0.01 rad.
  const glm::dvec3 error = 0.1 * glm::dvec3(std::fabs(g.x), std::fabs(g.y), std::fabs(g.z));
  EXPECT_FALSE(normalCertain(j, g, error));
  EXPECT_FALSE(normalCertainWithoutU(j, g, error));
  EXPECT_TRUE(normalCertain(j, g, 1e-6 * error));
  EXPECT_FALSE(normalCertain(j, glm::dvec3(0.0), error)); // a singular point: no normal to certify
}

} // namespace
} // namespace sc
