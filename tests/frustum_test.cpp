// The frustum map L: pixel rays, tight near/far planes, clip intervals, the Jacobian.
#include "core/frustum.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace sc {
namespace {

TEST(Frustum, PixelCentersAreRaysThroughTheEye) {
  ClipVolume clip;
  clip.radius = 2.0;
  const Camera cam = defaultCamera(clip);
  const FrustumMap map(cam, clip, 1.5);
  for (double u : {0.1, 0.5, 0.93})
    for (double v : {0.2, 0.5, 0.8}) {
      const glm::dvec3 a = map.worldFromFrustum(u, v, 0.0) - cam.eye;
      const glm::dvec3 b = map.worldFromFrustum(u, v, 1.0) - cam.eye;
      EXPECT_NEAR(glm::length(glm::cross(glm::normalize(a), glm::normalize(b))), 0.0, 1e-12);
    }
  // The image center looks at the target; v grows downward, u to the right.
  const glm::dvec3 center = glm::normalize(map.worldFromFrustum(0.5, 0.5, 0.5) - cam.eye);
  EXPECT_NEAR(glm::dot(center, glm::normalize(cam.target - cam.eye)), 1.0, 1e-12);
  EXPECT_GT(glm::dot(map.worldFromFrustum(0.5, 0.0, 0.5) - map.worldFromFrustum(0.5, 1.0, 0.5), map.up()), 0.0);
  EXPECT_GT(glm::dot(map.worldFromFrustum(1.0, 0.5, 0.5) - map.worldFromFrustum(0.0, 0.5, 0.5), map.right()), 0.0);
}

TEST(Frustum, NearAndFarHugTheClipSphere) {
  ClipVolume clip;
  clip.radius = 1.5;
  clip.center = {0.5, -0.2, 0.1};
  Camera cam = defaultCamera(clip);
  const FrustumMap map(cam, clip, 1.0);
  const double dist = glm::length(cam.eye - clip.center);
  EXPECT_NEAR(map.nearDistance(), dist - 1.5, 1e-12);
  EXPECT_NEAR(map.farDistance(), dist + 1.5, 1e-12);
  // The center ray's clip interval spans exactly the sphere's diameter: w in [0, 1].
  const Interval i = map.clipInterval(0.5, 0.5);
  EXPECT_NEAR(i.lo, 0.0, 1e-9);
  EXPECT_NEAR(i.hi, 1.0, 1e-9);
  // A corner ray of the default view misses the sphere (it is framed with a margin).
  EXPECT_TRUE(map.clipInterval(0.0, 0.0).empty());
}

TEST(Frustum, OrthographicRaysAreParallel) {
  ClipVolume clip;
  const Camera cam = defaultCamera(clip, Projection::Orthographic);
  const FrustumMap map(cam, clip, 1.0);
  const glm::dvec3 d1 = map.farPoint(0.1, 0.2) - map.nearPoint(0.1, 0.2);
  const glm::dvec3 d2 = map.farPoint(0.9, 0.7) - map.nearPoint(0.9, 0.7);
  EXPECT_NEAR(glm::length(d1 - d2), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(d1), 2.0, 1e-12); // depth range = sphere diameter
}

TEST(Frustum, BoxAndNoneClipping) {
  ClipVolume box;
  box.shape = ClipShape::Box;
  box.halfExtent = {1, 1, 1};
  Camera cam;
  cam.eye = {0, 0, 5};
  const FrustumMap map(cam, box, 1.0);
  // Looking straight down -z at the unit cube: near plane at the closest corner depth.
  EXPECT_NEAR(map.nearDistance(), 4.0, 1e-12);
  const Interval i = map.clipInterval(0.5, 0.5);
  ASSERT_FALSE(i.empty());
  EXPECT_NEAR(glm::length(map.worldFromFrustum(0.5, 0.5, i.lo) - glm::dvec3(0, 0, 1)), 0.0, 1e-9);
  EXPECT_NEAR(glm::length(map.worldFromFrustum(0.5, 0.5, i.hi) - glm::dvec3(0, 0, -1)), 0.0, 1e-9);
  ClipVolume none;
  none.shape = ClipShape::None;
  none.radius = 2.0;
  const FrustumMap open(cam, none, 1.0);
  EXPECT_NEAR(open.nearDistance(), 3.0, 1e-12);
  EXPECT_NEAR(open.farDistance(), 7.0, 1e-12);
  EXPECT_EQ(open.clipInterval(0.0, 0.0).lo, 0.0);
  EXPECT_EQ(open.clipInterval(0.0, 0.0).hi, 1.0);
}

TEST(Frustum, JacobianMatchesFiniteDifferences) {
  ClipVolume clip;
  const FrustumMap map(defaultCamera(clip), clip, 1.3);
  const double u = 0.3, v = 0.6, w = 0.45, h = 1e-6;
  const glm::dmat3 j = map.jacobian(u, v, w);
  const glm::dvec3 du = (map.worldFromFrustum(u + h, v, w) - map.worldFromFrustum(u - h, v, w)) / (2 * h);
  const glm::dvec3 dv = (map.worldFromFrustum(u, v + h, w) - map.worldFromFrustum(u, v - h, w)) / (2 * h);
  const glm::dvec3 dw = (map.worldFromFrustum(u, v, w + h) - map.worldFromFrustum(u, v, w - h)) / (2 * h);
  EXPECT_NEAR(glm::length(j[0] - du), 0.0, 1e-7);
  EXPECT_NEAR(glm::length(j[1] - dv), 0.0, 1e-7);
  EXPECT_NEAR(glm::length(j[2] - dw), 0.0, 1e-7);
}

TEST(Frustum, DegenerateCamerasAreErrors) {
  ClipVolume clip;
  Camera cam;
  cam.eye = cam.target;
  EXPECT_THROW(FrustumMap(cam, clip, 1.0), CameraError);
  cam.eye = {0, 5, 0};
  EXPECT_THROW(FrustumMap(cam, clip, 1.0), CameraError); // up parallel to view
  cam.eye = {0, 0, 5};
  cam.fovYDegrees = 180;
  EXPECT_THROW(FrustumMap(cam, clip, 1.0), CameraError);
}

} // namespace
} // namespace sc
