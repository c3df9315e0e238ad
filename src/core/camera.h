// Camera and clip volume: what the user looks at, and which part of space can hold surface.
#pragma once

#include <glm/vec3.hpp>

namespace sc {

enum class Projection { Perspective, Orthographic };

struct Camera {
  Projection projection = Projection::Perspective;
  glm::dvec3 eye{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fovYDegrees = 30.0; // perspective: vertical field of view
  double orthoHeight = 2.0;  // orthographic: height of the view in world units
};

enum class ClipShape { Sphere, Box, None };

// Sphere: center and radius. Box: center and half extents. None: no per-ray clipping; the
// frustum's near and far planes still enclose the sphere (center, radius), so depth stays
// finite and the frustum form keeps its accuracy (the surface outside that sphere is not drawn).
struct ClipVolume {
  ClipShape shape = ClipShape::Sphere;
  glm::dvec3 center{0.0};
  double radius = 1.0;
  glm::dvec3 halfExtent{1.0};

  // Radius of a sphere around center that holds the whole volume.
  double boundingRadius() const;
};

// The default view direction (toward the eye), a slightly raised three-quarter view.
glm::dvec3 defaultViewDirection();

// A camera that frames the clip volume's bounding sphere: it fills the view's height with a
// small margin, looking at its center from defaultViewDirection().
Camera defaultCamera(const ClipVolume& clip, Projection projection = Projection::Perspective,
                     double fovYDegrees = 30.0);

// The camera turned by turns * 360 degrees about the line through its target along its up
// vector (turntables, the GPU benchmark's turning camera): the eye moves, target and up stay.
Camera turnedAboutUp(const Camera& camera, double turns);

} // namespace sc
