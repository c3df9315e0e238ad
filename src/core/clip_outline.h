// The clip volume's outline on the image: a convex polygon in (u, v) that holds every pixel
// center whose ray can meet the clip volume. The GPU renderer draws its root pass over this
// polygon only (render/gpu/gpu_renderer.cpp), so pixels of the background cost nothing.
//
// Sphere: the rays from the eye that touch it form a circular cone (half-angle α, sin α = r/D).
// The K-gon of directions a + (tan α / cos(π/K)) (cos θ_i b1 + sin θ_i b2) circumscribes the
// cone's cross-section in the plane x·a = 1, so the polyhedral cone it spans holds the circular
// one; the projection onto the image plane maps lines to lines, so the projected K-gon holds the
// sphere's projection (exactly, as long as every direction points in front of the eye). Box:
// the convex hull of its 8 projected corners. Orthographic views project along F instead.
#pragma once

#include "core/frustum.h"

#include <glm/vec2.hpp>

#include <vector>

namespace sc {

inline constexpr int kClipOutlineSides = 16; // sphere; area 1.3% above the disc's

// Counter-clockwise vertices in (u, v), or empty when the outline is the whole image (no clip
// volume, the eye inside or beside it).
std::vector<glm::dvec2> clipOutline(const FrustumMap& map);

} // namespace sc
