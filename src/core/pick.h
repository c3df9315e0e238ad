// The surface point under a pixel: what the viewer zooms toward (the wheel keeps it under the
// cursor) and re-centres on (a double click).
#pragma once

#include "core/expr/tape.h"
#include "core/frustum.h"

#include <glm/vec3.hpp>

#include <optional>

namespace sc {

// The first root of f along the ray (u, v) in its clip interval, by Bernstein arithmetic on the
// tape (core/ray_polynomial.h: exact to its own bound, so at any zoom), as a world point; none
// where the ray misses the clip volume or the surface. The finder's best point is taken where it
// cannot certify one (a ray through a node: a double root): a place to zoom toward, not a pixel
// of a picture.
std::optional<glm::dvec3> surfacePointAt(const expr::Tape& formula, const FrustumMap& map, double u, double v);

} // namespace sc
