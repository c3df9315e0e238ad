// .jsurf import: every supported key mapped, unsupported keys reported, errors with file:line.
#include "core/expr/polynomial.h"
#include "core/jsurf.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
  EXPECT_EQ(unsupported, (std::vector<std::string>{"antialiasing_level", "camera_transform"}));
}

TEST(Jsurf, RotationTurnsTheCameraTheOtherWay) {
  std::vector<std::string> unsupported;
  const Scene s = loadJsurf(kData + "rotated.jsurf", unsupported);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->projection, Projection::Perspective);
  EXPECT_DOUBLE_EQ(s.camera->fovYDegrees, 40.0);
  // SURFER turns the surface by M (x -> -z...); Surfcast looks from M^T (0,0,1) = (-1,0,0).
  EXPECT_NEAR(glm::length(glm::normalize(s.camera->eye) - glm::dvec3(-1, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(s.camera->up - glm::dvec3(0, 1, 0)), 0.0, 1e-12);
  EXPECT_TRUE(unsupported.empty());
}

TEST(Jsurf, MalformedValuesNameTheLine) {
  std::vector<std::string> unsupported;
  try {
    loadJsurf(kData + "malformed.jsurf", unsupported);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("malformed.jsurf:3: rotation_matrix needs 16 numbers, found 3"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parseJsurf("scale_factor=1\n", "x.jsurf", unsupported), SceneError);
}

} // namespace
} // namespace sc
