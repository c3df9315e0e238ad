// The clip volume's outline (core/clip_outline.h): it holds every pixel center whose ray meets
// the clip volume, for spheres and boxes, perspective and orthographic, partly outside the
// image too; it is tight for a sphere; it is the whole image where it cannot be a polygon.
#include "core/clip_outline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace sc {
namespace {

bool inside(const std::vector<glm::dvec2>& polygon, const glm::dvec2& p) {
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[(i + 1) % polygon.size()];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0.0) return false;
  }
  return true;
}

struct Coverage {
  long inClip = 0, inOutline = 0, missed = 0;
};

// Pixel centers of an n x n image: in the clip volume, in the outline, in the clip volume but
// not in the outline (must be none).
Coverage cover(const FrustumMap& map, int n) {
  const ClipOutline outline = clipOutline(map);
  Coverage c;
  for (int q = 0; q < n; ++q)
    for (int p = 0; p < n; ++p) {
      const glm::dvec2 uv((p + 0.5) / n, (q + 0.5) / n);
      const bool clip = !map.clipInterval(uv.x, uv.y).empty();
      const bool in = outline.wholeImage || inside(outline.vertices, uv);
      c.inClip += clip;
      c.inOutline += in;
      c.missed += clip && !in;
    }
  return c;
}

TEST(ClipOutline, HoldsEveryPixelWhoseRayMeetsTheClipVolume) {
  ClipVolume sphere;
  sphere.radius = 1.5;
  sphere.center = {0.3, -0.2, 0.1};
  ClipVolume box;
  box.shape = ClipShape::Box;
  box.halfExtent = {1.0, 0.5, 2.0};
  box.center = {-0.2, 0.1, 0.3};
  int cases = 0;
  for (const ClipVolume& clip : {sphere, box})
    for (Projection projection : {Projection::Perspective, Projection::Orthographic})
      for (double zoom : {1.0, 0.45}) { // 0.45: the volume reaches past the image's edges
        Camera cam = defaultCamera(clip, projection);
        cam.fovYDegrees *= zoom;
        cam.orthoHeight *= zoom;
        cam.up = glm::dvec3(0.2, 1.0, 0.3);
        for (double aspect : {1.0, 1.6}) {
          const FrustumMap map(cam, clip, aspect);
          const Coverage c = cover(map, 200);
          const std::string what = std::string(clip.shape == ClipShape::Sphere ? "sphere" : "box") +
                                   (projection == Projection::Perspective ? " perspective" : " orthographic") +
                                   " zoom " + std::to_string(zoom) + " aspect " + std::to_string(aspect);
          EXPECT_GT(c.inClip, 1000) << what;
          EXPECT_EQ(c.missed, 0) << what;
          EXPECT_FALSE(clipOutline(map).wholeImage) << what;
          ++cases;
        }
      }
  EXPECT_EQ(cases, 16);
}

TEST(ClipOutline, IsTightAroundASphere) {
  ClipVolume clip;
  clip.radius = 2.0;
  for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    const FrustumMap map(defaultCamera(clip, projection), clip, 1.0);
    const Coverage c = cover(map, 400);
    ASSERT_GT(c.inClip, 0);
    // The 16-gon exceeds the disc by 1.3%, the margin by 0.2%; pixels add a little.
    EXPECT_LT(static_cast<double>(c.inOutline) / static_cast<double>(c.inClip), 1.03);
    EXPECT_LT(c.inOutline, 400L * 400L); // the default view frames the sphere with a margin
  }
}

TEST(ClipOutline, IsTheWholeImageWithoutAPolygon) {
  ClipVolume clip;
  Camera inside;
  inside.eye = {0.2, 0.1, 0.3}; // in the clip sphere
  EXPECT_TRUE(clipOutline(FrustumMap(inside, clip, 1.0)).wholeImage);
  EXPECT_EQ(cover(FrustumMap(inside, clip, 1.0), 50).missed, 0);
  ClipVolume none;
  none.shape = ClipShape::None;
  EXPECT_TRUE(clipOutline(FrustumMap(defaultCamera(none), none, 1.0)).wholeImage);
}

// Zoomed in 10^2 .. 10^8 on a point inside the clip volume (the view then sees only its inside),
// and on points near its rim (its edge crosses the image): the outline still holds every pixel
// whose ray meets the volume, and its vertices stay within the widened image, where a
// rasterizer takes them exactly (they reached 10^8 image widths before they were clipped).
TEST(ClipOutline, StaysWithinTheImageZoomedIn) {
  ClipVolume sphere;
  sphere.radius = 3.479;
  ClipVolume box;
  box.shape = ClipShape::Box;
  box.halfExtent = {1.5, 1.2, 2.0};
  int cases = 0;
  for (const ClipVolume& clip : {sphere, box})
    for (Projection projection : {Projection::Perspective, Projection::Orthographic})
      for (double zoom : {1e-2, 1e-5, 1e-8})
        for (const glm::dvec3& target : {glm::dvec3(1.0, 1.0, -1.0), glm::dvec3(1.4999, 0.2, 0.1)}) {
          Camera cam;
          cam.projection = projection;
          cam.eye = {3.4, 3.8, 0.6};
          cam.target = target;
          cam.fovYDegrees = 30.0 * zoom;
          cam.orthoHeight = 4.0 * zoom;
          const FrustumMap map(cam, clip, 1.0);
          const ClipOutline outline = clipOutline(map);
          const std::string what = std::string(clip.shape == ClipShape::Sphere ? "sphere" : "box") +
                                   (projection == Projection::Perspective ? " perspective" : " orthographic") +
                                   " zoom " + std::to_string(zoom) + " target x " + std::to_string(target.x);
          const Coverage c = cover(map, 64);
          EXPECT_EQ(c.missed, 0) << what;
          EXPECT_GT(c.inClip, 0) << what;
          if (outline.wholeImage) continue;
          for (const glm::dvec2& v : outline.vertices) {
            EXPECT_GE(std::min(v.x, v.y), -kClipOutlineImageMargin) << what;
            EXPECT_LE(std::max(v.x, v.y), 1.0 + kClipOutlineImageMargin) << what;
          }
          ++cases;
        }
  EXPECT_GE(cases, 20);
}

TEST(ClipOutline, IsEmptyWhereTheVolumeMissesTheImage) {
  ClipVolume clip;
  Camera cam;
  cam.eye = {0.0, 0.0, 10.0};
  cam.target = {4.0, 0.0, 0.0}; // the unit sphere well to the left of a 10° view
  cam.fovYDegrees = 10.0;
  const FrustumMap map(cam, clip, 1.0);
  const ClipOutline outline = clipOutline(map);
  EXPECT_FALSE(outline.wholeImage);
  EXPECT_TRUE(outline.vertices.empty());
  EXPECT_EQ(cover(map, 50).inClip, 0);
}

TEST(ClipOutline, ClipsAConvexPolygonToTheSquare) {
  // A diamond reaching 10^9 out on each axis: the square itself is left.
  const std::vector<glm::dvec2> diamond{{0.5, -1e9}, {1e9, 0.5}, {0.5, 1e9}, {-1e9, 0.5}};
  const std::vector<glm::dvec2> square = clipToSquare(diamond, 0.0, 1.0);
  ASSERT_EQ(square.size(), 4u);
  for (const glm::dvec2& v : square) {
    EXPECT_TRUE(v.x == 0.0 || v.x == 1.0) << v.x;
    EXPECT_TRUE(v.y == 0.0 || v.y == 1.0) << v.y;
  }
  // A triangle across one corner: the corner's part, a quadrilateral.
  const std::vector<glm::dvec2> corner = clipToSquare({{0.5, -0.5}, {1.5, 0.5}, {0.5, 0.5}}, 0.0, 1.0);
  EXPECT_EQ(corner.size(), 4u);
  EXPECT_TRUE(clipToSquare({{2.0, 2.0}, {3.0, 2.0}, {2.0, 3.0}}, 0.0, 1.0).empty());
}

} // namespace
} // namespace sc
