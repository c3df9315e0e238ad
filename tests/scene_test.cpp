// Scene files: the gallery loads, and errors name file:line.
#include "core/scene.h"
#include "support/gallery.h"

#include <gtest/gtest.h>

namespace sc {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "test.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scene, WholeGalleryLoadsAndCompiles) {
  const std::vector<Scene> gallery = test::loadGallery();
  EXPECT_EQ(gallery.size(), 49u);
  for (const Scene& s : gallery) {
    EXPECT_FALSE(s.name.empty());
    EXPECT_FALSE(s.source.empty()) << s.name;
    EXPECT_GT(s.clip.radius, 0.0) << s.name;
    EXPECT_NO_THROW(expr::compileFormula(s.formula, s.parameterValues())) << s.name;
  }
}

TEST(Scene, FullSceneParses) {
  const Scene s = parseScene(R"(
name = "t"
background = [1, 1, 1, 0]
formula = "x^2+y^2+z^2-a"
[parameters]
a = { value = 0.5, min = 0, max = 2 }
[clip]
shape = "box"
radius = 1.5
[camera]
projection = "orthographic"
eye = [0, 0, 4]
[material.front]
color = [1, 0, 0]
[[light]]
direction = [0, 0, 1]
)",
                             "t.toml");
  EXPECT_EQ(s.clip.shape, ClipShape::Box);
  EXPECT_DOUBLE_EQ(s.parameterValues().at("a"), 0.5);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->projection, Projection::Orthographic);
  EXPECT_EQ(s.shading.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(s.shading.background.a, 0.0);
}

TEST(Scene, ErrorsNameFileAndLine) {
  EXPECT_EQ(errorOf("formula = \"x\"\ncolour = 3\n").substr(0, 12), "test.toml:2:");
  EXPECT_NE(errorOf("formula = \"x\"\ncolour = 3\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(errorOf("formula = 3\n").find("test.toml:1: formula must be a string"), std::string::npos);
  EXPECT_NE(errorOf("formula = \"x\"\n[clip]\nradius = -1\n").find("test.toml:3:"), std::string::npos);
  EXPECT_NE(errorOf("formula = \"x\"\n[clip]\nshape = \"cone\"\n").find("sphere"), std::string::npos);
  EXPECT_NE(errorOf("formula = \"x\"\n[camera]\neye = [1, 2]\n").find("test.toml:3: camera eye must be an array of 3"),
            std::string::npos);
  EXPECT_NE(errorOf("formula = \"x\n").find("test.toml:1:"), std::string::npos);
  EXPECT_NE(errorOf("name = \"x\"\n").find("no formula"), std::string::npos);
}

} // namespace
} // namespace sc

namespace sc {
namespace {

TEST(Scene, WrittenSceneReadsBackTheSame) {
  for (const Scene& original : test::loadGallery()) {
    Scene s = original;
    s.camera = s.effectiveCamera();
    s.camera->eye += glm::dvec3(0.125, -0.25, 0.0);
    const Scene back = parseScene(sceneToToml(s), "written.toml");
    EXPECT_EQ(back.formula, s.formula);
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.parameterValues(), s.parameterValues());
    EXPECT_EQ(back.clip.radius, s.clip.radius);
    ASSERT_TRUE(back.camera);
    EXPECT_EQ(back.camera->eye, s.camera->eye);
    EXPECT_EQ(back.camera->fovYDegrees, s.camera->fovYDegrees);
    EXPECT_EQ(back.shading.lights.size(), s.shading.lights.size());
    EXPECT_EQ(back.shading.front.color, s.shading.front.color);
  }
}

} // namespace
} // namespace sc
