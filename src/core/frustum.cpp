#include "core/frustum.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sc {
namespace {

// Depth range (along forward) that the clip volume occupies.
void depthRange(const ClipVolume& clip, const glm::dvec3& eye, const glm::dvec3& forward, double& lo, double& hi) {
  if (clip.shape == ClipShape::Box) {
    lo = 1e300;
    hi = -1e300;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 s((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
      const double depth = glm::dot(clip.center + s * clip.halfExtent - eye, forward);
      lo = std::min(lo, depth);
      hi = std::max(hi, depth);
    }
    return;
  }
  // Sphere, and None (which still bounds the frustum by the sphere: see camera.h).
  const double dc = glm::dot(clip.center - eye, forward);
  lo = dc - clip.radius;
  hi = dc + clip.radius;
}

// Roots of a w^2 + b w + c = 0, numerically stable (no cancellation in -b ± sqrt).
bool solveQuadratic(double a, double b, double c, double& r0, double& r1) {
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0 || a == 0.0) return false;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  r0 = q / a;
  r1 = q != 0.0 ? c / q : r0;
  if (r0 > r1) std::swap(r0, r1);
  return true;
}

} // namespace

FrustumMap::FrustumMap(const Camera& camera, const ClipVolume& clip, double aspect) : m_clip(clip) {
  const glm::dvec3 view = camera.target - camera.eye;
  if (!(glm::length(view) > 0.0)) throw CameraError("camera eye and target coincide: move the eye or the target");
  m_eye = camera.eye;
  m_forward = glm::normalize(view);
  const glm::dvec3 side = glm::cross(m_forward, camera.up);
  if (!(glm::length(side) > 1e-12 * glm::length(camera.up)))
    throw CameraError("camera up vector is parallel to the view direction: choose another --up");
  m_right = glm::normalize(side);
  m_up = glm::cross(m_right, m_forward);
  if (!(aspect > 0.0) || !std::isfinite(aspect)) throw CameraError("image aspect ratio must be positive");

  double lo, hi;
  depthRange(clip, m_eye, m_forward, lo, hi);
  m_perspective = camera.projection == Projection::Perspective;
  if (m_perspective) {
    if (!(camera.fovYDegrees > 0.0 && camera.fovYDegrees < 180.0))
      throw CameraError("field of view must be between 0 and 180 degrees");
    // Rays start at the eye: the near plane must lie in front of it. An eye inside the clip
    // volume gets a near plane close to the eye (a small fraction of the volume's size).
    const double minNear = 1e-4 * clip.boundingRadius();
    m_near = std::max(lo, minNear);
    m_far = hi > m_near ? hi : 2.0 * m_near; // a volume behind the eye: nothing visible
    const double tanHalf = std::tan(0.5 * camera.fovYDegrees * std::numbers::pi / 180.0);
    m_nearHalfH = m_near * tanHalf;
    m_farHalfH = m_far * tanHalf;
  } else {
    if (!(camera.orthoHeight > 0.0)) throw CameraError("orthographic view height must be positive");
    m_near = lo;
    m_far = hi;
    m_nearHalfH = m_farHalfH = 0.5 * camera.orthoHeight;
  }
  m_nearHalfW = aspect * m_nearHalfH;
  m_farHalfW = aspect * m_farHalfH;
}

glm::dvec3 FrustumMap::nearPoint(double u, double v) const {
  return m_eye + m_near * m_forward + (2.0 * u - 1.0) * m_nearHalfW * m_right + (1.0 - 2.0 * v) * m_nearHalfH * m_up;
}

glm::dvec3 FrustumMap::farPoint(double u, double v) const {
  return m_eye + m_far * m_forward + (2.0 * u - 1.0) * m_farHalfW * m_right + (1.0 - 2.0 * v) * m_farHalfH * m_up;
}

glm::dvec3 FrustumMap::worldFromFrustum(double u, double v, double w) const {
  return (1.0 - w) * nearPoint(u, v) + w * farPoint(u, v);
}

glm::dvec3 FrustumMap::frustumFromWorld(const glm::dvec3& p) const {
  const glm::dvec3 d = p - m_eye;
  const double z = glm::dot(d, m_forward);
  const double scale = m_perspective ? m_near / z : 1.0; // onto the near rectangle
  const double u = 0.5 * (glm::dot(d, m_right) * scale / m_nearHalfW + 1.0);
  const double v = 0.5 * (1.0 - glm::dot(d, m_up) * scale / m_nearHalfH);
  return {u, v, (z - m_near) / (m_far - m_near)};
}

glm::dmat3 FrustumMap::jacobian(double u, double v, double w) const {
  const double halfW = (1.0 - w) * m_nearHalfW + w * m_farHalfW;
  const double halfH = (1.0 - w) * m_nearHalfH + w * m_farHalfH;
  return glm::dmat3(2.0 * halfW * m_right, -2.0 * halfH * m_up, farPoint(u, v) - nearPoint(u, v));
}

Interval FrustumMap::clipInterval(double u, double v) const {
  Interval full{0.0, 1.0};
  if (m_clip.shape == ClipShape::None) return full;
  const glm::dvec3 p = nearPoint(u, v);
  const glm::dvec3 d = farPoint(u, v) - p;
  Interval r;
  if (m_clip.shape == ClipShape::Sphere) {
    // |p + w d - c|^2 = radius^2
    const glm::dvec3 pc = p - m_clip.center;
    if (!solveQuadratic(glm::dot(d, d), 2.0 * glm::dot(d, pc), glm::dot(pc, pc) - m_clip.radius * m_clip.radius, r.lo,
                        r.hi))
      return Interval{};
  } else {
    // Slabs: per axis, the w where p + w d crosses center ± halfExtent.
    r = full;
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = m_clip.center[axis] - m_clip.halfExtent[axis];
      const double hi = m_clip.center[axis] + m_clip.halfExtent[axis];
      if (d[axis] == 0.0) {
        if (p[axis] < lo || p[axis] > hi) return Interval{};
        continue;
      }
      double t0 = (lo - p[axis]) / d[axis];
      double t1 = (hi - p[axis]) / d[axis];
      if (t0 > t1) std::swap(t0, t1);
      r.lo = std::max(r.lo, t0);
      r.hi = std::min(r.hi, t1);
    }
  }
  r.lo = std::max(r.lo, 0.0);
  r.hi = std::min(r.hi, 1.0);
  return r;
}

} // namespace sc
