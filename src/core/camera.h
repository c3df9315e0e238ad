// Camera and clip volume: what the user looks at, and which part of space can hold surface.
#pragma once

#include <glm/vec3.hpp>

#include <string>

namespace sc {

enum class Projection { Perspective, Orthographic };

// Where the pixels of an image sample the view. Centers: pixel x of a W-wide image at
// (x + 0.5) / W across it (Surfcast, OpenGL). Corners: at x / (W - 1), the border pixels on
// the view's edges (jsurf, hence SURFER; .jsurf files open with it, so that they show the
// picture jsurf draws to the pixel: a ring one or two pixels wide moved by half a pixel at
// the border matched jsurf's with coverage IoU 0.74, and 1.0 on its grid).
enum class PixelGrid { Centers, Corners };

// "centers" or "corners": the name scene files, SURFER files (surfcast_pixel_grid) and the
// Python package give a grid; parsePixelGrid returns false for any other name.
const char* pixelGridName(PixelGrid grid);
bool parsePixelGrid(const std::string& name, PixelGrid& grid);

struct Camera {
  Projection projection = Projection::Perspective;
  glm::dvec3 eye{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fovYDegrees = 30.0; // perspective: vertical field of view
  double orthoHeight = 2.0;  // orthographic: height of the view in world units
  PixelGrid pixelGrid = PixelGrid::Centers;
};

// The camera (on Centers) and the aspect ratio whose view of a width x height image is
// `camera`'s on its pixel grid. For Corners the view widens by W / (W - 1) across and
// H / (H - 1) up: pixel x lies x - (W - 1) / 2 pixels from the middle on both grids, so the
// two agree where a pixel spans V / (W - 1) of a view V, i.e. a centre-sampled view of
// V W / (W - 1). (Images one pixel wide or high stay as they are.)
struct ImageView {
  Camera camera;
  double aspect = 1.0;
};
ImageView imageView(const Camera& camera, int width, int height);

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
