// An independent first-root oracle for the CPU renderer's tests.
//
// It shares no code with the frustum-form path: its own camera rays in world space, the
// formula evaluated by walking the folded tree (not the tape), per-ray interpolation of
// f(o + t dir) on the ray's clipped interval at d+1 Chebyshev points, Bernstein coefficients
// by its own Gaussian elimination in long double, and first-root isolation by midpoint
// Bernstein bisection (not control-polygon subdivision) with a multiple-root check at the
// deepest level.
#pragma once

#include "core/camera.h"
#include "core/expr/ast.h"

#include <glm/vec3.hpp>

namespace sc::test {

struct OracleHit {
  bool hit = false;
  glm::dvec3 position{0.0};
  double t = 0.0; // distance along the unit ray direction from its origin
};

class RayOracle {
public:
  RayOracle(const expr::Tree& folded, int degree, const Camera& camera, const ClipVolume& clip, int width, int height);
  OracleHit trace(int p, int q) const;

private:
  const expr::Tree& m_formula;
  int m_degree;
  Camera m_camera;
  ClipVolume m_clip;
  int m_width, m_height;
  glm::dvec3 m_forward, m_right, m_up;
};

} // namespace sc::test
