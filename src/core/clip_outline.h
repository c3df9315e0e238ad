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
//
// The polygon is then clipped, in double, to the image widened by kClipOutlineImageMargin. Why:
// zoomed in, the clip volume's projection is 10^6 and more image widths across, and a
// rasterizer cannot take such vertices: llvmpipe's fixed-point edge equations overflow, and a
// GPU's clipper computes the cut vertices in float, off by about 2^-24 of their coordinates
// (tens of pixels at 10^9 pixels). Either leaves a band of pixels that see the surface
// uncovered: no ray, no mark, a picture wrong without a word (Cayley's cubic zoomed 10^6 onto
// its node: tests/deep_zoom_test.cpp). Clipped, every vertex lies within a pixel or two of the image.
#pragma once

#include "core/frustum.h"

#include <glm/vec2.hpp>

#include <vector>

namespace sc {

inline constexpr int kClipOutlineSides = 16; // sphere; area 1.3% above the disc's
// In (u, v) beyond the image on each side: pixel centers lie at least half a pixel inside it,
// so any margin > 0 keeps every one; 1/16 keeps the vertices' coordinates small and exact.
inline constexpr double kClipOutlineImageMargin = 0.0625;

struct ClipOutline {
  // No polygon: every pixel may see the clip volume (no clip volume, the eye inside or beside it).
  bool wholeImage = true;
  // Else the polygon's vertices in (u, v), counter-clockwise, within the widened image; empty
  // where the clip volume lies wholly outside the image (no pixel can see it).
  std::vector<glm::dvec2> vertices;
};

ClipOutline clipOutline(const FrustumMap& map);

// The part of the convex polygon `polygon` (counter-clockwise) inside [lo, hi]^2, counter-
// clockwise (Sutherland–Hodgman, one half-plane at a time; convex in, convex out).
std::vector<glm::dvec2> clipToSquare(const std::vector<glm::dvec2>& polygon, double lo, double hi);

} // namespace sc
