// The frustum map L: the unit cube (u, v, w) onto the view frustum.
//
//   Pn(u,v) = E + n F + (2u-1) wn R + (1-2v) hn U          near rectangle
//   Pf(u,v) = E + f F + (2u-1) wf R + (1-2v) hf U          far rectangle
//   L(u,v,w) = (1-w) Pn(u,v) + w Pf(u,v)
// E eye, (R, U, F) the camera frame (right, up, forward), n < f the near and far distances.
// v runs downward so that v_q = (q + 0.5) / H for pixel row q counted from the top.
// Perspective: wf/wn = hf/hn = f/n (every ray passes through E). Orthographic: wf = wn, hf = hn.
// L is affine in each of u, v, w separately, so g = f∘L has degree <= d in each (docs/method.md §2).
// n and f are fitted tightly around the clip volume, so w in [0,1] spans only depths where
// surface can be visible.
#pragma once

#include "core/camera.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <stdexcept>

namespace sc {

struct Interval {
  double lo = 0.0;
  double hi = -1.0;
  bool empty() const { return !(lo <= hi); }
};

class CameraError : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

class FrustumMap {
public:
  // aspect = width / height of the image. Throws CameraError for a degenerate camera (eye on
  // the target, up parallel to the view direction, field of view outside (0, 180)).
  FrustumMap(const Camera& camera, const ClipVolume& clip, double aspect);

  glm::dvec3 worldFromFrustum(double u, double v, double w) const;
  // Its inverse: the (u, v, w) of a world point in front of the eye (depth z along F: the
  // point's ray meets the near plane at z = n, and w = (z - n) / (f - n) as L is affine in w).
  glm::dvec3 frustumFromWorld(const glm::dvec3& p) const;
  // Columns: ∂L/∂u, ∂L/∂v, ∂L/∂w at (u, v, w).
  glm::dmat3 jacobian(double u, double v, double w) const;

  glm::dvec3 nearPoint(double u, double v) const;
  glm::dvec3 farPoint(double u, double v) const;

  // The part of the ray (u, v, w in [0,1]) inside the clip volume, as an interval of w.
  Interval clipInterval(double u, double v) const;

  // A pixel's height in the world at the middle depth, for an image `height` pixels high.
  double pixelHeight(int height) const { return (m_nearHalfH + m_farHalfH) / height; }
  // A width in the world, at most `pixels` of pixelHeight(height) wide. Why: a certain root's
  // position (δ) and the finder's tolerance are set in the clip volume's units, which zoomed in
  // are many images wide (at 10^6 zoom, 5e-4 R is 140 images): there a root within δ of the
  // first could be the cone's second sheet. Capped, they stay a fraction of a pixel.
  double pixelCapped(double world, int height, double pixels) const {
    return std::min(world, pixels * pixelHeight(height));
  }

  double nearDistance() const { return m_near; }
  double farDistance() const { return m_far; }
  double nearHalfWidth() const { return m_nearHalfW; }
  double nearHalfHeight() const { return m_nearHalfH; }
  double farHalfWidth() const { return m_farHalfW; }
  double farHalfHeight() const { return m_farHalfH; }
  const glm::dvec3& eye() const { return m_eye; }
  const glm::dvec3& right() const { return m_right; }
  const glm::dvec3& up() const { return m_up; }
  const glm::dvec3& forward() const { return m_forward; }
  const ClipVolume& clip() const { return m_clip; }
  bool perspective() const { return m_perspective; }

private:
  glm::dvec3 m_eye, m_right, m_up, m_forward;
  double m_near = 0, m_far = 1;
  double m_nearHalfW = 1, m_nearHalfH = 1, m_farHalfW = 1, m_farHalfH = 1;
  bool m_perspective = true;
  ClipVolume m_clip;
};

} // namespace sc
