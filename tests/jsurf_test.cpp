// .jsurf import: every supported key mapped, unsupported keys reported, errors with file:line.
#include "core/expr/polynomial.h"
#include "core/frustum.h"
#include "core/jsurf.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace sc {
namespace {

const std::string kData = std::string(SURFCAST_TESTS) + "/data/";

TEST(Jsurf, BarthMapsEveryKey) {
  std::vector<std::string> unsupported;
  const Scene s = loadJsurf(kData + "barth.jsurf", unsupported);
  EXPECT_EQ(s.name, "barth");
  EXPECT_EQ(expr::compileFormula(s.formula, s.parameterValues()).degree, 6) << s.formula;
  EXPECT_DOUBLE_EQ(s.parameterValues().at("a"), 1.0);
  EXPECT_NEAR(s.clip.radius, std::pow(10.0, 0.34), 1e-12);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->projection, Projection::Orthographic);
  EXPECT_NEAR(s.camera->orthoHeight, 2.0 * s.clip.radius, 1e-12);
  EXPECT_NEAR(glm::length(glm::normalize(s.camera->eye) - glm::dvec3(0, 0, 1)), 0.0, 1e-12);
  EXPECT_EQ(s.shading.front.color, glm::dvec3(0.9, 0.7, 0.1));
  EXPECT_DOUBLE_EQ(s.shading.front.specular, 0.5); // SURFER's spelling specular_iIntensity
  EXPECT_DOUBLE_EQ(s.shading.back.specular, 0.25);
  EXPECT_DOUBLE_EQ(s.shading.front.shininess, 30.0);
  ASSERT_EQ(s.shading.lights.size(), 2u); // light 2 is OFF
  EXPECT_EQ(s.shading.lights[0].color, glm::dvec3(0.5));
  EXPECT_EQ(s.shading.background, glm::dvec4(1.0));
  std::sort(unsupported.begin(), unsupported.end());
  EXPECT_EQ(unsupported, (std::vector<std::string>{"antialiasing_level"}));
}

// jsurf's convention (FileFormat.load, RayCreator): the camera-space eye, view direction and
// up vector go to the surface's space by S T C^-1, T = rotation_matrix (row-major, applied to
// column vectors), C = camera_transform, S = 10^scale_factor. rotated.jsurf turns by 90 degrees
// about y (M (0,0,1) = (1,0,0)) with the camera 3 radii out: the eye at +x, looking down -x.
TEST(Jsurf, RotationMatrixAsJsurfAppliesIt) {
  std::vector<std::string> unsupported;
  const Scene s = loadJsurf(kData + "rotated.jsurf", unsupported);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->projection, Projection::Perspective);
  EXPECT_DOUBLE_EQ(s.camera->fovYDegrees, 40.0);
  const double r = std::pow(10.0, 0.1);
  EXPECT_NEAR(glm::length(s.camera->eye - glm::dvec3(3.0 * r, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(glm::normalize(s.camera->target - s.camera->eye) - glm::dvec3(-1, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(s.camera->up - glm::dvec3(0, 1, 0)), 0.0, 1e-12);
  EXPECT_TRUE(unsupported.empty());
}

std::string viewFile(const std::string& rotation, const std::string& camera) {
  return "surface_equation=x^2+y^2+z^2-1\nrotation_matrix=" + rotation + "\ncamera_transform=" + camera + "\n";
}

// About each axis and a general rotation, with the eye 2 out along camera-space z.
TEST(Jsurf, RotationsAboutEachAxis) {
  struct Case {
    const char* name;
    std::string rotation;
    glm::dvec3 eye, up; // M (0,0,2) and M (0,1,0)
  };
  const double c = std::sqrt(0.5);
  const std::string q = std::to_string(c);
  const std::vector<Case> cases{
      {"x by 90", "1 0 0 0  0 0 -1 0  0 1 0 0  0 0 0 1", {0, -2, 0}, {0, 0, 1}},
      {"y by 90", "0 0 1 0  0 1 0 0  -1 0 0 0  0 0 0 1", {2, 0, 0}, {0, 1, 0}},
      {"z by 90", "0 -1 0 0  1 0 0 0  0 0 1 0  0 0 0 1", {0, 0, 2}, {-1, 0, 0}},
      // y by 45 then x by 90: rows of Rx(90) Ry(45)
      {"general", q + " 0 " + q + " 0  " + q + " 0 " + "-" + q + " 0  0 1 0 0  0 0 0 1", {2 * c, -2 * c, 0}, {0, 0, 1}},
  };
  for (const Case& k : cases) {
    std::vector<std::string> unsupported;
    const Scene s = parseJsurf(viewFile(k.rotation, "1 0 0 0  0 1 0 0  0 0 1 -2  0 0 0 1"), "view.jsurf", unsupported);
    ASSERT_TRUE(s.camera) << k.name;
    EXPECT_EQ(s.camera->projection, Projection::Orthographic) << k.name;
    // Orthographic: the eye steps back to outside the ball along the same view line.
    EXPECT_NEAR(glm::length(glm::normalize(s.camera->eye) - glm::normalize(k.eye)), 0.0, 1e-6) << k.name;
    EXPECT_NEAR(glm::length(s.camera->up - k.up), 0.0, 1e-6) << k.name;
    EXPECT_NEAR(glm::length(s.camera->target), 0.0, 1e-6) << k.name;
  }
}

TEST(Jsurf, ScaleFactorCameraHeightAndParameters) {
  std::vector<std::string> unsupported;
  const Scene s = parseJsurf("surface_equation=x^2+y^2+z^2-a*b\nsurface_parameter_a=0.5\nsurface_parameter_b=2\n"
                             "scale_factor=-0.5\ncamera_height=3\ncamera_transform=1 0 0 0 0 1 0 0 0 0 1 -1 0 0 0 1\n",
                             "p.jsurf", unsupported);
  EXPECT_NEAR(s.clip.radius, std::pow(10.0, -0.5), 1e-15);
  EXPECT_NEAR(s.camera->orthoHeight, 3.0 * std::pow(10.0, -0.5), 1e-15); // camera space scaled by S
  EXPECT_DOUBLE_EQ(s.parameterValues().at("a"), 0.5);
  EXPECT_DOUBLE_EQ(s.parameterValues().at("b"), 2.0);
  // A surface_transform_matrix that is no similarity would make the clip sphere an ellipsoid.
  EXPECT_THROW(parseJsurf("surface_equation=x\nsurface_transform_matrix=2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n", "e.jsurf",
                          unsupported),
               SceneError);
}

// Export, then import: the same scene, on the whole gallery's one-surface opaque scenes (the
// lights' distance aside: jsurf's lights are points, Surfcast's directions).
TEST(Jsurf, ExportThenImportIsTheIdentityOnTheGallery) {
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SURFCAST_ASSETS) + "/surfaces")) {
    if (e.path().extension() != ".toml") continue;
    const Scene a = loadScene(e.path().string());
    if (a.layered()) continue; // `surfcast export` refuses those (tests/cli_test.sh)
    std::vector<std::string> unsupported;
    const Scene b = parseJsurf(sceneToJsurf(a), "export.jsurf", unsupported);
    EXPECT_TRUE(unsupported.empty()) << a.name;
    // The formula as typed, less its /* comments */ (jsurf's parser takes none).
    EXPECT_EQ(expr::compileFormula(b.formula, b.parameterValues()).degree,
              expr::compileFormula(a.formula, a.parameterValues()).degree)
        << a.name;
    EXPECT_EQ(b.formula.find("/*"), std::string::npos) << a.name;
    EXPECT_EQ(b.parameterValues(), a.parameterValues()) << a.name;
    EXPECT_NEAR(b.clip.radius, a.clip.radius, 1e-12 * a.clip.radius) << a.name;
    EXPECT_NEAR(glm::length(b.clip.center - a.clip.center), 0.0, 1e-12) << a.name;
    const Camera ca = a.effectiveCamera(), cb = b.effectiveCamera();
    EXPECT_EQ(cb.projection, ca.projection) << a.name;
    EXPECT_EQ(cb.pixelGrid, ca.pixelGrid) << a.name; // surfcast_pixel_grid=centers
    const double scale = a.clip.radius;
    EXPECT_NEAR(glm::length(cb.target - ca.target), 0.0, 1e-9 * scale) << a.name;
    EXPECT_NEAR(glm::length(glm::normalize(cb.eye - cb.target) - glm::normalize(ca.eye - ca.target)), 0.0, 1e-9)
        << a.name;
    EXPECT_NEAR(glm::length(cb.up - glm::normalize(ca.up - glm::dot(ca.up, glm::normalize(ca.eye - ca.target)) *
                                                               glm::normalize(ca.eye - ca.target))),
                0.0, 1e-9)
        << a.name;
    if (ca.projection == Projection::Perspective) {
      EXPECT_NEAR(glm::length(cb.eye - ca.eye), 0.0, 1e-9 * scale) << a.name;
      EXPECT_NEAR(cb.fovYDegrees, ca.fovYDegrees, 1e-12) << a.name;
    } else {
      EXPECT_NEAR(cb.orthoHeight, ca.orthoHeight, 1e-12 * scale) << a.name;
    }
    EXPECT_EQ(b.shading.front.color, a.shading.front.color) << a.name;
    EXPECT_EQ(b.shading.back.shininess, a.shading.back.shininess) << a.name;
    ASSERT_EQ(b.shading.lights.size(), a.shading.lights.size()) << a.name;
    for (std::size_t i = 0; i < a.shading.lights.size(); ++i) {
      EXPECT_NEAR(
          glm::length(glm::normalize(b.shading.lights[i].direction) - glm::normalize(a.shading.lights[i].direction)),
          0.0, 1e-12)
          << a.name;
      EXPECT_NEAR(glm::length(b.shading.lights[i].color - a.shading.lights[i].color), 0.0, 1e-12) << a.name;
    }
    EXPECT_EQ(glm::dvec3(b.shading.background), glm::dvec3(a.shading.background)) << a.name;
    ++checked;
  }
  EXPECT_EQ(checked, 49); // the one-surface opaque scenes: jsurf holds one opaque surface
}

// jsurf samples pixel x of a W-wide image at x / (W - 1) across its view: SURFER's files open
// on that grid (PixelGrid::Corners), which imageView turns into a wider centre-sampled view, so
// that the first and last pixels' rays run along the view's edges; a file Surfcast wrote
// keeps its scene's grid.
TEST(Jsurf, FilesFromSurferSampleJsurfsPixelGrid) {
  std::vector<std::string> unsupported;
  const Scene s = loadJsurf(kData + "barth.jsurf", unsupported);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->pixelGrid, PixelGrid::Corners);
  for (const Projection projection : {Projection::Orthographic, Projection::Perspective}) {
    Camera cam = *s.camera;
    cam.projection = projection;
    cam.fovYDegrees = 40.0;
    const int width = 7, height = 5;
    const ImageView view = imageView(cam, width, height);
    EXPECT_EQ(view.camera.pixelGrid, PixelGrid::Centers);
    const FrustumMap corners(cam, s.clip, static_cast<double>(width) / height); // the view on its edges
    const FrustumMap centres(view.camera, s.clip, view.aspect);
    // Pixel (x, y)'s centre on `centres` is the point x / (W - 1), y / (H - 1) of `corners`,
    // compared as ray directions from the eye in perspective, as points on the near plane
    // (the same for both: it depends on the clip volume only) in orthographic views.
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{6, 4}, std::pair{3, 1}}) {
      const auto direction = [](const FrustumMap& m, double u, double v) {
        return glm::normalize(m.nearPoint(u, v) - m.eye());
      };
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      const double uc = x / (width - 1.0), vc = y / (height - 1.0);
      if (projection == Projection::Perspective) {
        EXPECT_NEAR(glm::length(direction(centres, u, v) - direction(corners, uc, vc)), 0.0, 1e-12) << x << "," << y;
      } else {
        EXPECT_NEAR(glm::length(centres.nearPoint(u, v) - corners.nearPoint(uc, vc)), 0.0, 1e-12 * s.clip.radius)
            << x << "," << y;
      }
    }
  }
  // Surfcast's own scenes go out with their grid and come back with it.
  Scene ours = s;
  ours.camera->pixelGrid = PixelGrid::Centers;
  const std::string text = sceneToJsurf(ours);
  EXPECT_NE(text.find("surfcast_pixel_grid=centers"), std::string::npos);
  EXPECT_EQ(parseJsurf(text, "ours.jsurf", unsupported).camera->pixelGrid, PixelGrid::Centers);
  EXPECT_EQ(parseJsurf(sceneToJsurf(s), "again.jsurf", unsupported).camera->pixelGrid, PixelGrid::Corners);
}

TEST(Jsurf, MalformedValuesNameTheLine) {
  std::vector<std::string> unsupported;
  try {
    loadJsurf(kData + "malformed.jsurf", unsupported);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("malformed.jsurf:3: rotation_matrix needs 16 numbers, found 3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parseJsurf("scale_factor=1\n", "x.jsurf", unsupported), SceneError);
}

} // namespace
} // namespace sc
