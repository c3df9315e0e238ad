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
  EXPECT_EQ(gallery.size(), 55u);
  int layered = 0;
  for (const Scene& s : gallery) {
    EXPECT_FALSE(s.name.empty());
    EXPECT_FALSE(s.source.empty()) << s.name;
    EXPECT_GT(s.clip.radius, 0.0) << s.name;
    for (int i = 0; i < s.surfaceCount(); ++i)
      EXPECT_NO_THROW(expr::compileFormula(s.surface(i).formula, s.surface(i).parameterValues())) << s.name;
    layered += s.layered();
  }
  EXPECT_EQ(layered, 6) << "the gallery's compositing scenes (several or translucent surfaces)";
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
  EXPECT_NE(errorOf("formula = \"x\"\n[camera]\npixel_grid = \"middle\"\n")
                .find("test.toml:3: camera pixel_grid must be \"centers\" or \"corners\""),
            std::string::npos);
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
    s.camera->pixelGrid = s.name.size() % 2 ? PixelGrid::Corners : PixelGrid::Centers; // both, over the gallery
    const Scene back = parseScene(sceneToToml(s), "written.toml");
    EXPECT_EQ(back.formula, s.formula);
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.parameterValues(), s.parameterValues());
    EXPECT_EQ(back.clip.radius, s.clip.radius);
    ASSERT_TRUE(back.camera);
    EXPECT_EQ(back.camera->eye, s.camera->eye);
    EXPECT_EQ(back.camera->fovYDegrees, s.camera->fovYDegrees);
    EXPECT_EQ(back.camera->pixelGrid, s.camera->pixelGrid);
    EXPECT_EQ(back.shading.lights.size(), s.shading.lights.size());
    EXPECT_EQ(back.shading.front.color, s.shading.front.color);
  }
}

} // namespace
} // namespace sc

namespace sc {
namespace {

// [[surface]] tables: the first is the scene's own fields, the scene's [parameters] are shared
// (each surface's own win), and the scene reads back the same from its TOML.
TEST(Scene, SurfaceTablesParseAndReadBack) {
  const Scene s = parseScene(R"(
name = "pair"
[parameters]
a = 0.5
[[surface]]
formula = "x^2+y^2+z^2-a"
opacity = 0.4
[surface.material.front]
color = [0.1, 0.2, 0.3]
[[surface]]
formula = "z-a*x"
parameters = { a = 0.25 }
visible = false
)",
                             "pair.toml");
  ASSERT_EQ(s.surfaceCount(), 2);
  EXPECT_EQ(s.formula, "x^2+y^2+z^2-a");
  EXPECT_EQ(s.opacity, 0.4);
  EXPECT_EQ(s.shading.front.color, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.parameterValues().at("a"), 0.5);
  const SceneSurface second = s.surface(1);
  EXPECT_EQ(second.formula, "z-a*x");
  EXPECT_EQ(second.parameterValues().at("a"), 0.25);
  EXPECT_EQ(second.opacity, 1.0);
  EXPECT_FALSE(second.visible);
  EXPECT_TRUE(s.layered());
  const Scene back = parseScene(sceneToToml(s), "written.toml");
  ASSERT_EQ(back.surfaceCount(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(back.surface(i).formula, s.surface(i).formula);
    EXPECT_EQ(back.surface(i).parameterValues(), s.surface(i).parameterValues());
    EXPECT_EQ(back.surface(i).opacity, s.surface(i).opacity);
    EXPECT_EQ(back.surface(i).visible, s.surface(i).visible);
    EXPECT_EQ(back.surface(i).front.color, s.surface(i).front.color);
  }
  EXPECT_FALSE(back.intersectionLines);
  EXPECT_TRUE(parseScene(sceneToToml(parseScene("intersection_lines = true\n[[surface]]\nformula = \"x\"\n", "l.toml")),
                         "written.toml")
                  .intersectionLines);
  EXPECT_NE(errorOf("intersection_lines = 1\nformula = \"x\"\n").find("test.toml:1: intersection_lines must be true"),
            std::string::npos);
  // A one-surface file: unchanged, and opaque unless it says otherwise.
  const Scene one = parseScene("formula = \"x\"\n", "one.toml");
  EXPECT_EQ(one.surfaceCount(), 1);
  EXPECT_FALSE(one.layered());
  EXPECT_TRUE(parseScene("formula = \"x\"\nopacity = 0.5\n", "one.toml").layered());
}

TEST(Scene, SurfaceTableErrorsNameFileAndLine) {
  EXPECT_NE(errorOf("surface = []\n").find("test.toml:1: surface must be an array of tables"), std::string::npos);
  std::string ten;
  for (int i = 0; i < 10; ++i) ten += "[[surface]]\nformula = \"x\"\n";
  EXPECT_NE(errorOf(ten).find("test.toml:19: at most 9 [[surface]] tables"), std::string::npos);
  EXPECT_NE(errorOf("[[surface]]\nformula = \"x\"\nopacity = 1.5\n").find("test.toml:3: opacity must be in 0..1"),
            std::string::npos);
  EXPECT_NE(errorOf("formula = \"x\"\n[[surface]]\nformula = \"y\"\n").find("test.toml:1: 'formula' belongs in the"),
            std::string::npos);
  EXPECT_NE(errorOf("[[surface]]\nopacity = 1\n").find("test.toml:1: [[surface]] needs a formula"), std::string::npos);
  EXPECT_NE(errorOf("opacity = -0.1\nformula = \"x\"\n").find("test.toml:1: opacity must be in 0..1"),
            std::string::npos);
}

// A typed formula's parameters (the viewer's and the page's sliders): one per identifier in the
// formula's order, known ones with their value and range, new ones 1 in [0, 2]; what the formula
// no longer names is gone. rememberParameter keeps the last of each name.
TEST(Scene, AFormulasParametersKeepWhatIsKnown) {
  std::vector<ParameterRange> known{{"a", 0.3, -1.0, 1.0}, {"gone", 5.0, 0.0, 9.0}};
  rememberParameter(known, {"a", 0.4, -1.0, 1.0});
  rememberParameter(known, {"c", 2.5, 2.0, 3.0});
  ASSERT_EQ(known.size(), 3u);
  EXPECT_EQ(known[0].value, 0.4);
  const std::vector<ParameterRange> p = formulaParameters("x^2 + b*y^2 + a*z^2 - c", known);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].name, "b");
  EXPECT_EQ(p[0].value, 1.0);
  EXPECT_EQ(p[0].min, 0.0);
  EXPECT_EQ(p[0].max, 2.0);
  EXPECT_EQ(p[1].name, "a");
  EXPECT_EQ(p[1].value, 0.4);
  EXPECT_EQ(p[1].min, -1.0);
  EXPECT_EQ(p[2].name, "c");
  EXPECT_EQ(p[2].value, 2.5);
  EXPECT_THROW(formulaParameters("x^2 +", known), expr::FormulaError);
}

} // namespace
} // namespace sc
