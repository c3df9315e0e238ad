#include "app/viewer/orbit_camera.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sc::app {

void OrbitCamera::reset(const Camera& camera, double clipRadius, const glm::dvec3& clipCenter) {
  m_base = camera;
  m_target = camera.target;
  m_clipCenter = clipCenter;
  m_radius = clipRadius;
  const glm::dvec3 offset = camera.eye - camera.target;
  const double distance = std::max(glm::length(offset), 1e-9);
  m_distancePerRadius = distance / clipRadius;
  m_orthoPerRadius = camera.orthoHeight / clipRadius;
  // The orbit's frame: the scene camera's up (a scene may look with z up, as SURFER's files and
  // the Villarceau scene do; +y where none is usable), and the eye's direction across it, so
  // that yaw 0 and the pitch give back the scene's own eye and up. Before, up was always +y and a
  // z-up scene opened turned on its side in the viewer and the web page.
  const double upLength = glm::length(camera.up);
  m_up = upLength > 0.0 ? camera.up / upLength : glm::dvec3(0.0, 1.0, 0.0);
  glm::dvec3 across = offset - glm::dot(offset, m_up) * m_up;
  if (glm::length(across) < 1e-12 * distance) // looking along up: any direction across it
    across = std::abs(m_up.x) < 0.9 ? glm::cross(m_up, glm::dvec3(1.0, 0.0, 0.0)) : glm::cross(m_up, glm::dvec3(0.0, 0.0, 1.0));
  m_back = glm::normalize(across);
  m_side = glm::cross(m_up, m_back);
  m_yaw = 0.0;
  m_pitch = std::asin(std::clamp(glm::dot(offset, m_up) / distance, -1.0, 1.0));
}

void OrbitCamera::rotate(double dx, double dy, int viewHeight) {
  const double perPixel = std::numbers::pi / std::max(1, viewHeight); // half a turn per view height
  m_yaw -= dx * perPixel;
  m_pitch = std::clamp(m_pitch + dy * perPixel, -1.55, 1.55);
}

void OrbitCamera::pan(double dx, double dy, int viewHeight) {
  const Camera c = camera();
  const glm::dvec3 forward = glm::normalize(c.target - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double perPixel = 2.0 * m_radius / std::max(1, viewHeight);
  m_target += (-dx * right + dy * up) * perPixel;
}

void OrbitCamera::zoom(double steps) { m_radius *= std::pow(0.9, steps); }

void OrbitCamera::zoomAbout(const glm::dvec3& point, double steps) {
  const double factor = std::pow(0.9, steps);
  m_target = point + (m_target - point) * factor;
  m_clipCenter = point + (m_clipCenter - point) * factor;
  m_radius *= factor;
}

void OrbitCamera::recentre(const glm::dvec3& point) {
  m_target = point;
  m_clipCenter = point;
}

Camera OrbitCamera::camera() const {
  Camera c = m_base;
  const glm::dvec3 dir = std::cos(m_pitch) * std::sin(m_yaw) * m_side + std::sin(m_pitch) * m_up +
                         std::cos(m_pitch) * std::cos(m_yaw) * m_back;
  c.target = m_target;
  c.eye = m_target + m_distancePerRadius * m_radius * dir;
  c.up = m_up;
  c.orthoHeight = m_orthoPerRadius * m_radius;
  return c;
}

Scene viewedScene(const Scene& scene, const OrbitCamera& orbit) {
  Scene s = scene;
  s.camera = orbit.camera();
  const double scale = orbit.clipRadius() / scene.clip.radius;
  s.clip.radius = orbit.clipRadius();
  s.clip.center = orbit.clipCenter();
  s.clip.halfExtent = scene.clip.halfExtent * scale;
  return s;
}

} // namespace sc::app
