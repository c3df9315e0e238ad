// The viewer's camera: an orbit around the target (yaw, pitch, distance), zoom as SURFER does
// it (the visible ball grows or shrinks, the camera keeps framing it), and pan.
#pragma once

#include "core/camera.h"

namespace sc::app {

class OrbitCamera {
public:
  // Starts from a scene's camera and clip radius.
  void reset(const Camera& camera, double clipRadius);

  // Mouse motion in pixels of a view of the given height.
  void rotate(double dxPixels, double dyPixels, int viewHeight);
  void pan(double dxPixels, double dyPixels, int viewHeight);
  // Wheel steps: positive zooms in (the visible ball shrinks by 10% per step).
  void zoom(double steps);

  Camera camera() const;
  double clipRadius() const { return m_radius; }

private:
  Camera m_base; // projection, field of view, up
  glm::dvec3 m_target{0.0};
  double m_yaw = 0, m_pitch = 0;
  double m_distancePerRadius = 3.0;
  double m_radius = 1.0;
  double m_orthoPerRadius = 2.0;
};

} // namespace sc::app
