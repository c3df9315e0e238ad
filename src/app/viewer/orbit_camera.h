// The viewer's camera: an orbit around the target (yaw, pitch, distance), zoom as SURFER does
// it (the visible ball grows or shrinks, the camera keeps framing it), and pan. Zoom toward a
// point (the surface under the cursor) scales the view and the ball about that point, so that it
// stays where it is on the screen; nothing bounds it but double's range (10^-7 of the clip
// radius and back is a few hundred wheel steps).
#pragma once

#include "core/camera.h"
#include "core/scene.h"

namespace sc::app {

class OrbitCamera {
public:
  // Starts from a scene's camera and clip ball.
  void reset(const Camera& camera, double clipRadius, const glm::dvec3& clipCenter);

  // Mouse motion in pixels of a view of the given height.
  void rotate(double dxPixels, double dyPixels, int viewHeight);
  void pan(double dxPixels, double dyPixels, int viewHeight);
  // Wheel steps: positive zooms in (the visible ball shrinks by 10% per step) about its centre.
  void zoom(double steps);
  // The same about `point`: the target, the ball's centre and the eye move toward it by the
  // ball's factor, a similarity about the point that keeps it, and every ray through it, fixed.
  void zoomAbout(const glm::dvec3& point, double steps);
  // The view and the ball centred on `point`, their size kept (a double click).
  void recentre(const glm::dvec3& point);

  Camera camera() const;
  double clipRadius() const { return m_radius; }
  const glm::dvec3& clipCenter() const { return m_clipCenter; }

private:
  Camera m_base; // projection, field of view, up
  glm::dvec3 m_target{0.0};
  glm::dvec3 m_clipCenter{0.0};
  // The orbit's frame (reset): the scene camera's up, and the eye's side and back across it;
  // yaw turns about m_up from m_back toward m_side, pitch lifts toward m_up.
  glm::dvec3 m_up{0.0, 1.0, 0.0}, m_back{0.0, 0.0, 1.0}, m_side{1.0, 0.0, 0.0};
  double m_yaw = 0, m_pitch = 0;
  double m_distancePerRadius = 3.0;
  double m_radius = 1.0;
  double m_orthoPerRadius = 2.0;
};

// `scene` as the orbit shows it (the viewer and the web page): its camera from the orbit, and
// its clip volume scaled about the orbit's centre as the zoom scaled the ball (a box's half
// extents with its radius, so that a box-clipped scene opens as `surfcast render` draws it and
// zooms as a ball does).
Scene viewedScene(const Scene& scene, const OrbitCamera& orbit);

} // namespace sc::app
