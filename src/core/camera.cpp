#include "core/camera.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sc {

double ClipVolume::boundingRadius() const { return shape == ClipShape::Box ? glm::length(halfExtent) : radius; }

glm::dvec3 defaultViewDirection() { return glm::normalize(glm::dvec3(0.45, 0.35, 1.0)); }

Camera defaultCamera(const ClipVolume& clip, Projection projection, double fovYDegrees) {
  constexpr double kMargin = 1.04; // the sphere's outline stays just inside the image
  const double r = clip.boundingRadius();
  Camera cam;
  cam.projection = projection;
  cam.target = clip.center;
  cam.up = {0.0, 1.0, 0.0};
  cam.fovYDegrees = fovYDegrees;
  const double halfAngle = 0.5 * fovYDegrees * std::numbers::pi / 180.0;
  // A sphere of radius r seen from distance D subtends half-angle asin(r/D).
  const double distance = projection == Projection::Perspective ? kMargin * r / std::sin(halfAngle) : 3.0 * r;
  cam.eye = clip.center + distance * defaultViewDirection();
  cam.orthoHeight = 2.0 * kMargin * r;
  return cam;
}

Camera turnedAboutUp(const Camera& camera, double turns) {
  Camera turned = camera;
  const glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), 2.0 * std::numbers::pi * turns, camera.up);
  turned.eye = camera.target + glm::dvec3(turn * glm::dvec4(camera.eye - camera.target, 0.0));
  return turned;
}

const char* pixelGridName(PixelGrid grid) { return grid == PixelGrid::Corners ? "corners" : "centers"; }

bool parsePixelGrid(const std::string& name, PixelGrid& grid) {
  for (PixelGrid g : {PixelGrid::Centers, PixelGrid::Corners})
    if (name == pixelGridName(g)) {
      grid = g;
      return true;
    }
  return false;
}

ImageView imageView(const Camera& camera, int width, int height) {
  ImageView view{camera, static_cast<double>(width) / height};
  view.camera.pixelGrid = PixelGrid::Centers;
  if (camera.pixelGrid != PixelGrid::Corners || width < 2 || height < 2) return view;
  const double across = width / (width - 1.0), up = height / (height - 1.0);
  if (camera.projection == Projection::Perspective) {
    const double halfAngle = 0.5 * camera.fovYDegrees * std::numbers::pi / 180.0;
    view.camera.fovYDegrees = 2.0 * std::atan(std::tan(halfAngle) * up) * 180.0 / std::numbers::pi;
  } else {
    view.camera.orthoHeight *= up;
  }
  view.aspect *= across / up;
  return view;
}

} // namespace sc
