// Whether a hit's normal, ∇f = J^-T ∇g from the frustum form's ∇g = (∂g/∂u, ∂g/∂v, ∂g/∂w), is
// certain to within kCertainNormalAngle of the exact normal's direction at that point.
//
// Why: ∇g carries the frustum form's error, which has the size of g over the whole frustum
// (docs/method.md §7), while ∇f vanishes at a singular point. Zoomed in 10^6 onto a node the
// normals of G turned by up to 90° with every root certain (tests/deep_zoom_test.cpp). A
// renderer redoes a normal this test does not certify from the formula itself.
//
// The maths: with |δg_i| ≤ e_i the errors of the computed ∇g, the computed ∇f is off by
// δ = J^-T δg, |δ| ≤ E = Σ_i |a_i| e_i, a_i the columns of J^-T. If |∇f| ≥ L + E for a known L > E
// (L: a lower bound on the computed gradient's length), the angle between the computed and the
// exact ∇f is at most asin(E / (L − E))... ≤ kCertainNormalAngle where E ≤ sin(angle) (L − E).
// The GPU's root pass has no ∂g/∂u (shade.frag computes it); there L is the length of the
// computed gradient's part across a_u, which ∂g/∂u cannot change: a lower bound on |∇f| too.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace sc {

inline constexpr double kCertainNormalAngle = 0.01; // rad: below a grey level of most shading

// J: ∂L/∂(u, v, w) at the hit (FrustumMap::jacobian); g: ∇g; error: bounds on |δg_i|.
bool normalCertain(const glm::dmat3& jacobian, const glm::dvec3& g, const glm::dvec3& error);

// The same without ∂g/∂u (lib/normal_bound.glsl's twin): g.x is ignored.
bool normalCertainWithoutU(const glm::dmat3& jacobian, const glm::dvec3& g, const glm::dvec3& error);

} // namespace sc
