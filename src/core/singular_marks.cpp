#include "core/singular_marks.h"

#include "core/pick.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace sc {
namespace {

// Where p is in the picture, and whether the surface hides it. False where it is behind the
// eye or outside the picture.
bool markOf(const glm::dvec3& p, const expr::Tape& formula, const FrustumMap& map, int width, int height,
            SingularMark& mark) {
  const glm::dvec3 f = map.frustumFromWorld(p);
  if (!(f.z > -1e-9 && f.z < 1.0 + 1e-9) || !(f.x >= 0.0 && f.x < 1.0) || !(f.y >= 0.0 && f.y < 1.0)) return false;
  mark.x = f.x * width;
  mark.y = f.y * height;
  const std::optional<glm::dvec3> first = surfacePointAt(formula, map, f.x, f.y);
  const glm::dvec3 origin = map.perspective() ? map.eye() : map.nearPoint(f.x, f.y);
  const double along = glm::length(p - origin);
  mark.visible = !first || glm::length(*first - origin) >= along - map.pixelHeight(height);
  return true;
}

// Blends colour c with coverage a (0..1) into pixel (x, y).
void blend(Image& image, int x, int y, const glm::vec3& c, float a) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || !(a > 0.0f)) return;
  float* px = image.at(x, y);
  for (int k = 0; k < 3 && k < image.channels; ++k) px[k] = px[k] * (1.0f - a) + c[k] * a;
  if (image.channels > 3) px[3] = px[3] * (1.0f - a) + a;
}

// A disc (ring = false) or a ring of half-width `half` about the circle of radius r.
void drawRound(Image& image, double cx, double cy, double r, bool ring, double half, const glm::vec3& c) {
  const double reach = r + half + 1.0;
  for (int y = static_cast<int>(std::floor(cy - reach)); y <= static_cast<int>(std::ceil(cy + reach)); ++y)
    for (int x = static_cast<int>(std::floor(cx - reach)); x <= static_cast<int>(std::ceil(cx + reach)); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      const double coverage = ring ? half + 0.5 - std::fabs(d - r) : r + 0.5 - d;
      blend(image, x, y, c, static_cast<float>(std::clamp(coverage, 0.0, 1.0)));
    }
}

} // namespace

std::vector<SingularMark> singularMarks(const SingularReport& report, const expr::Tape& formula, const FrustumMap& map,
                                        int width, int height) {
  std::vector<SingularMark> marks;
  SingularMark m;
  for (const SingularPoint& p : report.points) {
    m.kind = p.kind;
    if (markOf(p.position, formula, map, width, height, m)) marks.push_back(m);
  }
  for (const UndecidedSet& u : report.undecided) {
    m.kind = u.kind;
    if (markOf(u.point, formula, map, width, height, m)) marks.push_back(m);
  }
  m.curve = true;
  for (const UndecidedSet& c : report.curves)
    for (const glm::dvec3& p : c.centres)
      if (markOf(p, formula, map, width, height, m)) marks.push_back(m);
  return marks;
}

glm::vec3 singularColor(SingularKind kind, bool curve) {
  if (curve) return {0.1f, 0.85f, 0.25f};
  switch (kind) {
  case SingularKind::Node: return {0.95f, 0.1f, 0.1f};
  case SingularKind::Isolated: return {1.0f, 0.85f, 0.0f};
  case SingularKind::Cusp: return {0.2f, 1.0f, 1.0f};
  case SingularKind::Degenerate: return {0.9f, 0.15f, 0.9f};
  }
  return {1.0f, 1.0f, 1.0f};
}

void drawSingularMarks(Image& image, const std::vector<SingularMark>& marks, double radius) {
  const glm::vec3 dark(0.05f, 0.05f, 0.05f);
  for (const SingularMark& m : marks) // curves first, under the points
    if (m.curve)
      blend(image, static_cast<int>(m.x), static_cast<int>(m.y), singularColor(m.kind, true), m.visible ? 1.0f : 0.35f);
  for (const SingularMark& m : marks) {
    if (m.curve) continue;
    const glm::vec3 c = singularColor(m.kind);
    if (m.visible) {
      drawRound(image, m.x, m.y, radius + 1.0, false, 0.0, dark);
      drawRound(image, m.x, m.y, radius, false, 0.0, c);
    } else {
      drawRound(image, m.x, m.y, radius, true, 1.5, dark);
      drawRound(image, m.x, m.y, radius, true, 0.75, c);
    }
  }
}

double singularMarkRadius(int width, int height) { return std::max(3.0, std::min(width, height) / 110.0); }

} // namespace sc
