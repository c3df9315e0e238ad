#include "core/clip_outline.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace sc {
namespace {

// Margin on every outline, so rounding never drops a pixel whose center lies on the edge.
constexpr double kMargin = 1e-3;

// (u, v) of the image-plane point the direction d (from the eye) passes through; none when it
// does not point in front of the eye. Perspective only.
std::optional<glm::dvec2> projectDirection(const FrustumMap& map, const glm::dvec3& d) {
  const double depth = glm::dot(d, map.forward());
  if (!(depth > 1e-9 * glm::length(d))) return std::nullopt;
  const double x = glm::dot(d, map.right()) / depth * map.nearDistance();
  const double y = glm::dot(d, map.up()) / depth * map.nearDistance();
  return glm::dvec2(0.5 + x / (2.0 * map.nearHalfWidth()), 0.5 - y / (2.0 * map.nearHalfHeight()));
}

// (u, v) of a world point: through the eye (perspective) or along F (orthographic).
std::optional<glm::dvec2> projectPoint(const FrustumMap& map, const glm::dvec3& p) {
  const glm::dvec3 d = p - map.eye();
  if (map.perspective()) return projectDirection(map, d);
  return glm::dvec2(0.5 + glm::dot(d, map.right()) / (2.0 * map.nearHalfWidth()),
                    0.5 - glm::dot(d, map.up()) / (2.0 * map.nearHalfHeight()));
}

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain: the convex hull, counter-clockwise in (u, v) as plotted with v up.
std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> p) {
  std::sort(p.begin(), p.end(),
            [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<glm::dvec2> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

std::vector<glm::dvec2> sphereOutline(const FrustumMap& map) {
  const ClipVolume& clip = map.clip();
  const double r = clip.radius * (1.0 + kMargin);
  const double widen = 1.0 / std::cos(std::numbers::pi / kClipOutlineSides);
  std::vector<glm::dvec2> out;
  if (!map.perspective()) {
    const std::optional<glm::dvec2> c = projectPoint(map, clip.center);
    for (int i = 0; i < kClipOutlineSides; ++i) {
      const double theta = 2.0 * std::numbers::pi * i / kClipOutlineSides;
      out.emplace_back(c->x + r * widen * std::cos(theta) / (2.0 * map.nearHalfWidth()),
                       c->y - r * widen * std::sin(theta) / (2.0 * map.nearHalfHeight()));
    }
    return convexHull(out);
  }
  const glm::dvec3 toCenter = clip.center - map.eye();
  const double distance = glm::length(toCenter);
  if (!(distance > r * (1.0 + kMargin))) return {}; // the eye inside or at the sphere
  const glm::dvec3 a = toCenter / distance;
  // b1, b2: any orthonormal pair perpendicular to the cone's axis a.
  const glm::dvec3 helper = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 b1 = glm::normalize(glm::cross(a, helper));
  const glm::dvec3 b2 = glm::cross(a, b1);
  const double tanAlpha = r / std::sqrt(distance * distance - r * r);
  for (int i = 0; i < kClipOutlineSides; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / kClipOutlineSides;
    const std::optional<glm::dvec2> p =
        projectDirection(map, a + tanAlpha * widen * (std::cos(theta) * b1 + std::sin(theta) * b2));
    if (!p) return {}; // the cone reaches behind the eye's image plane
    out.push_back(*p);
  }
  return convexHull(out); // orders the vertices counter-clockwise
}

std::vector<glm::dvec2> boxOutline(const FrustumMap& map) {
  const ClipVolume& clip = map.clip();
  std::vector<glm::dvec2> corners;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    const std::optional<glm::dvec2> p = projectPoint(map, clip.center + s * clip.halfExtent * (1.0 + kMargin));
    if (!p) return {};
    corners.push_back(*p);
  }
  return convexHull(corners);
}

// The part of `polygon` where s p[axis] <= s c (s = ±1), by walking its edges: keep the inside
// vertices and add the crossing of each edge that changes side, its coordinate on `axis` set to
// c exactly (the other one is off by ~2^-53 of the edge's coordinates, 1e-7 at 10^9: far
// inside the image margin).
std::vector<glm::dvec2> clipToHalfPlane(const std::vector<glm::dvec2>& polygon, int axis, double s, double c) {
  std::vector<glm::dvec2> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[(i + 1) % polygon.size()];
    const double da = s * (a[axis] - c), db = s * (b[axis] - c);
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
      glm::dvec2 x = a + (b - a) * (da / (da - db));
      x[axis] = c;
      out.push_back(x);
    }
  }
  return out;
}

} // namespace

std::vector<glm::dvec2> clipToSquare(const std::vector<glm::dvec2>& polygon, double lo, double hi) {
  std::vector<glm::dvec2> out = clipToHalfPlane(polygon, 0, 1.0, hi);
  out = clipToHalfPlane(out, 0, -1.0, lo);
  out = clipToHalfPlane(out, 1, 1.0, hi);
  out = clipToHalfPlane(out, 1, -1.0, lo);
  return out.size() >= 3 ? out : std::vector<glm::dvec2>{};
}

ClipOutline clipOutline(const FrustumMap& map) {
  std::vector<glm::dvec2> polygon;
  switch (map.clip().shape) {
  case ClipShape::Sphere: polygon = sphereOutline(map); break;
  case ClipShape::Box: polygon = boxOutline(map); break;
  case ClipShape::None: break;
  }
  if (polygon.empty()) return {};
  return {false, clipToSquare(polygon, -kClipOutlineImageMargin, 1.0 + kClipOutlineImageMargin)};
}

} // namespace sc
