#include "core/singular_scene.h"

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include <chrono>

namespace sc {
namespace {

// Inside the clip volume (the search box holds it).
bool inside(const ClipVolume& clip, const glm::dvec3& p) {
  if (clip.shape == ClipShape::Box) return glm::all(glm::lessThanEqual(glm::abs(p - clip.center), clip.halfExtent));
  return glm::length(p - clip.center) <= clip.radius;
}

} // namespace

int SingularReport::count(SingularKind kind) const {
  int n = 0;
  for (const SingularPoint& p : points) n += p.kind == kind;
  for (const UndecidedSet& u : undecided) n += u.kind == kind;
  return n;
}

std::string SingularReport::summary() const {
  return std::to_string(total()) + " singular points: " + std::to_string(count(SingularKind::Node)) + " nodes, " +
         std::to_string(count(SingularKind::Isolated)) + " isolated, " + std::to_string(count(SingularKind::Cusp)) +
         " cusps, " + std::to_string(count(SingularKind::Degenerate)) + " degenerate; " +
         std::to_string(points.size()) + " proven, " + std::to_string(undecided.size() + around.size()) +
         " undecided; " + std::to_string(curves.size()) + " curves";
}

SingularReport singularPointsIn(const expr::Expansion& f, int degree, const ClipVolume& clip, SingularOptions options) {
  const glm::dvec3 half = clip.shape == ClipShape::Box ? clip.halfExtent : glm::dvec3(clip.radius);
  const glm::dvec3 low = clip.center - half * 1.0123, high = clip.center + half * 1.0371;
  if (clip.shape != ClipShape::Box) {
    options.ballCenter = clip.center;
    options.ballRadius = clip.radius;
  }
  const auto start = std::chrono::steady_clock::now();
  SingularReport r;
  SingularSearch found;
  try {
    found = findSingularPoints(f, degree, low, high, options);
  } catch (SingularSearchStopped& stopped) {
    found = std::move(stopped.found);
    r.complete = false;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.boxes = found.boxes;
  for (const SingularPoint& p : found.points)
    if (inside(clip, p.position)) r.points.push_back(p);
  for (const SingularPoint& p : found.nearSingular)
    if (inside(clip, p.position)) r.nearSingular.push_back(p);
  for (const UndecidedSet& u : found.undecided)
    if (u.curve) r.curves.push_back(u);
    else if (inside(clip, u.point)) (u.atProvenPoint ? r.around : r.undecided).push_back(u);
  return r;
}

} // namespace sc
