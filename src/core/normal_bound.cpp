#include "core/normal_bound.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace sc {
namespace {

// E = Σ_i |a_i| e_i, a_i the columns of J^-T, widened by 1e-6 for its own rounding.
double errorOfGradient(const glm::dmat3& inverseTranspose, const glm::dvec3& error) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) e += glm::length(inverseTranspose[i]) * error[i];
  return e * (1.0 + 1e-6);
}

bool within(double lowerBound, double e) {
  return std::isfinite(lowerBound) && std::isfinite(e) && e <= std::sin(kCertainNormalAngle) * (lowerBound - e);
}

} // namespace

bool normalCertain(const glm::dmat3& jacobian, const glm::dvec3& g, const glm::dvec3& error) {
  const glm::dmat3 a = glm::inverse(glm::transpose(jacobian));
  return within(glm::length(a * g), errorOfGradient(a, error));
}

bool normalCertainWithoutU(const glm::dmat3& jacobian, const glm::dvec3& g, const glm::dvec3& error) {
  const glm::dmat3 a = glm::inverse(glm::transpose(jacobian));
  const glm::dvec3 part = g.y * a[1] + g.z * a[2];
  const glm::dvec3 across = glm::normalize(a[0]);
  return within(glm::length(part - glm::dot(part, across) * across), errorOfGradient(a, error));
}

} // namespace sc
