// The viewer's scene actions (app/viewer/viewer_actions.cpp) on a bare State: no window, no GL.
// Each edit either takes effect or leaves the scene on screen exactly as it was, with its own
// reason in the panel's message or the formula editor's error line.
#include "app/gallery.h"
#include "app/viewer/viewer_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace sc::app::viewer {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class ViewerActions : public ::testing::Test {
protected:
  void SetUp() override {
    setenv("SURFCAST_ASSETS", SURFCAST_ASSETS, 1);
    s.maxDegree = 32; // a driver with a limit below the language's 40
    Scene sphere;
    sphere.name = "sphere";
    sphere.formula = "x^2+y^2+z^2-1";
    ASSERT_TRUE(loadSceneIntoViewer(s, sphere, "sphere"));
  }
  State s;
};

TEST_F(ViewerActions, AFormulaTakesEffectAndATypoKeepsTheLastGoodSurface) {
  ASSERT_TRUE(applyFormula(s, "x^2+y^2+z^2-a"));
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-a");
  ASSERT_EQ(s.scene.parameters.size(), 1u);
  EXPECT_EQ(s.scene.parameters[0].value, 1.0); // a new parameter starts at 1 in [0, 2]
  EXPECT_EQ(s.scene.parameters[0].max, 2.0);
  EXPECT_TRUE(s.formulaError.empty());
  EXPECT_FALSE(applyFormula(s, "x^2+y^2+z^2-"));
  EXPECT_TRUE(contains(s.formulaError, "formula:1:13:")) << s.formulaError;
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-a"); // still on screen
  EXPECT_EQ(s.compiled->bound.degree, 2);
  EXPECT_FALSE(applyFormula(s, ""));
  EXPECT_TRUE(contains(s.formulaError, "empty formula")) << s.formulaError;
  EXPECT_FALSE(applyFormula(s, "x^2+sinh(y)"));
  EXPECT_TRUE(contains(s.formulaError, "unknown function 'sinh'")) << s.formulaError;
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-a");
}

// The list of surfaces: add, select, edit the selected one (formula, parameters, colours),
// hide, set the opacity, remove; bad values keep the scene with the reason.
TEST_F(ViewerActions, SurfacesAreAddedEditedHiddenAndRemoved) {
  addSurface(s);
  ASSERT_EQ(s.scene.surfaceCount(), 2);
  EXPECT_EQ(s.selected, 1);
  EXPECT_EQ(s.formulaText, "x^2+y^2+z^2-1");
  EXPECT_EQ(s.scene.surface(1).opacity, 0.5);
  ASSERT_EQ(s.compiled->surfaces.size(), 2u); // both drawn, composited
  // The editor edits the selected surface only; its parameters are its own.
  ASSERT_TRUE(applyFormula(s, "z-b*x"));
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-1");
  EXPECT_EQ(s.scene.surface(1).formula, "z-b*x");
  setParameter(s, "b", 0.25);
  EXPECT_EQ(s.scene.surface(1).parameterValues().at("b"), 0.25);
  EXPECT_TRUE(s.scene.parameters.empty());
  EXPECT_FALSE(applyFormula(s, "z-"));
  EXPECT_EQ(s.scene.surface(1).formula, "z-b*x"); // the typo kept the last good surface
  setSurfaceColors(s, 1, {0.1, 0.2, 0.3}, {0.3, 0.2, 0.1});
  EXPECT_EQ(s.scene.surface(1).front.color, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.scene.shading.front.color, ShadingModel{}.front.color);
  setSurfaceOpacity(s, 1, 1.5);
  EXPECT_TRUE(contains(s.message, "opacity 1.5: must be in 0..1")) << s.message;
  EXPECT_EQ(s.scene.surface(1).opacity, 0.5);
  setSurfaceOpacity(s, 0, 0.3);
  EXPECT_EQ(s.scene.opacity, 0.3);
  setSurfaceVisible(s, 0, false);
  ASSERT_EQ(s.compiled->surfaces.size(), 1u); // hidden: not drawn, still in the scene
  EXPECT_EQ(s.compiled->surfaces[0].index, 1);
  EXPECT_EQ(s.scene.surfaceCount(), 2);
  selectSurface(s, 0);
  EXPECT_EQ(s.formulaText, "x^2+y^2+z^2-1");
  selectSurface(s, 5);
  EXPECT_TRUE(contains(s.message, "no surface 6 (the scene has 2)")) << s.message;
  EXPECT_EQ(s.selected, 0);
  // Removing the first: the second takes its place.
  removeSurface(s, 0);
  ASSERT_EQ(s.scene.surfaceCount(), 1);
  EXPECT_EQ(s.scene.formula, "z-b*x");
  EXPECT_EQ(s.selected, 0);
  EXPECT_EQ(s.formulaText, "z-b*x");
  removeSurface(s, 0);
  EXPECT_TRUE(contains(s.message, "only surface stays")) << s.message;
  EXPECT_EQ(s.scene.surfaceCount(), 1);
  for (int i = 1; i < kMaxSurfaces; ++i) addSurface(s);
  EXPECT_EQ(s.scene.surfaceCount(), kMaxSurfaces);
  addSurface(s);
  EXPECT_TRUE(contains(s.message, "at most 9 surfaces")) << s.message;
  EXPECT_EQ(s.scene.surfaceCount(), kMaxSurfaces);
  // The view's request composites what the scene shows.
  const RenderRequest req = viewRequest(s, 64, 48, 1);
  EXPECT_EQ(req.surfaces.size(), static_cast<std::size_t>(kMaxSurfaces));
  EXPECT_FALSE(req.readBack);
}

TEST_F(ViewerActions, ADegreeTheDriverCannotDrawIsRefused) {
  EXPECT_FALSE(applyFormula(s, "x^34+y^34+z^34-1"));
  EXPECT_TRUE(contains(s.formulaError, "degree 34 is above what this GL driver draws (32)")) << s.formulaError;
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-1");
  EXPECT_TRUE(applyFormula(s, "x^32+y^32+z^32-1"));
}

TEST_F(ViewerActions, ParametersTakeFiniteValuesAndRangesMinBelowMax) {
  ASSERT_TRUE(applyFormula(s, "x^2+y^2+z^2-a"));
  setParameter(s, "a", 3.0);
  EXPECT_EQ(s.scene.parameters[0].value, 3.0);
  EXPECT_EQ(s.scene.parameters[0].max, 3.0); // a typed value outside the slider widens it
  setParameter(s, "a", std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(contains(s.message, "parameter a = nan is not a finite number: kept 3")) << s.message;
  EXPECT_EQ(s.scene.parameters[0].value, 3.0);
  setParameter(s, "b", 1.0);
  EXPECT_TRUE(contains(s.message, "no parameter 'b' in this formula (it has: a)")) << s.message;
  setParameterRange(s, "a", 2.0, 1.0);
  EXPECT_TRUE(contains(s.message, "range of a [2, 1]: needs finite MIN < MAX; kept [0, 3]")) << s.message;
  setParameterRange(s, "a", 0.0, 1.0); // the value is clamped into the new range
  EXPECT_EQ(s.scene.parameters[0].value, 1.0);
}

TEST_F(ViewerActions, AValueTheFormulaRefusesKeepsTheOldOne) {
  ASSERT_TRUE(applyFormula(s, "(x^2+y^2+z^2-1)*a"));
  setParameter(s, "a", 0.0); // identically zero there
  EXPECT_TRUE(contains(s.message, "parameter a = 0: ")) << s.message;
  EXPECT_TRUE(contains(s.message, "; kept 1")) << s.message;
  EXPECT_EQ(s.scene.parameters[0].value, 1.0);
}

TEST_F(ViewerActions, AnAnimationPausesOnceAtARefusedValue) {
  ASSERT_TRUE(applyFormula(s, "(x^2+y^2+z^2-1)*a"));
  setParameterRange(s, "a", 0.0, 1.0);
  setParameter(s, "a", 0.1);
  s.animation.playing = true;
  s.animation.direction = -1.0;
  s.animation.speed = 1.0;
  animateParameter(s, 0.05); // 0.1 -> 0.05
  EXPECT_NEAR(s.scene.parameters[0].value, 0.05, 1e-12);
  animateParameter(s, 0.2); // past 0: bounces at the range's end, a = 0, refused
  EXPECT_FALSE(s.animation.playing);
  EXPECT_TRUE(contains(s.message, "animation paused at a = 0.05 (0 was refused)")) << s.message;
}

TEST_F(ViewerActions, SceneFilesThatFailKeepTheSurface) {
  loadSceneFileIntoViewer(s, "/nonexistent/scene.toml");
  EXPECT_TRUE(contains(s.message, "kept the last good surface: scene file /nonexistent/scene.toml does not exist"))
      << s.message;
  loadSceneFileIntoViewer(s, std::string(SURFCAST_TESTS) + "/data/malformed.jsurf");
  EXPECT_TRUE(contains(s.message, "kept the last good surface: ")) << s.message;
  EXPECT_TRUE(contains(s.message, "malformed.jsurf:3: rotation_matrix needs 16 numbers")) << s.message;
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-1");
  loadSceneFileIntoViewer(s, std::string(SURFCAST_TESTS) + "/data/barth.jsurf");
  EXPECT_TRUE(contains(s.message, "loaded ")) << s.message;
  EXPECT_EQ(s.compiled->bound.degree, 6);
}

TEST_F(ViewerActions, SaveAsJsurfWritesWhatSurferOpens) {
  ASSERT_TRUE(applyFormula(s, "x^2+y^2+z^2-a"));
  const std::string path = testing::TempDir() + "surfcast-viewer-save.jsurf";
  saveSceneFile(s, path);
  EXPECT_EQ(s.message, "saved " + path);
  loadSceneFileIntoViewer(s, path); // and back, as SURFER's file
  EXPECT_TRUE(contains(s.message, "loaded " + path)) << s.message;
  EXPECT_EQ(s.scene.formula, "x^2+y^2+z^2-a");
  EXPECT_EQ(s.scene.parameters[0].value, 1.0);
  std::remove(path.c_str());
}

TEST_F(ViewerActions, TheGalleryStepsAndWraps) {
  s.gallery = {"sphere", "torus", "barth-sextic"};
  stepGallery(s, 1); // from nothing chosen: the first
  EXPECT_EQ(s.galleryIndex, 0);
  stepGallery(s, -1); // wraps to the last
  EXPECT_EQ(s.galleryIndex, 2);
  EXPECT_EQ(s.scene.name, "barth-sextic");
  EXPECT_EQ(s.compiled->bound.degree, 6);
  stepGallery(s, 1);
  EXPECT_EQ(s.galleryIndex, 0);
  EXPECT_EQ(s.compiled->bound.degree, 2);
}

} // namespace
} // namespace sc::app::viewer

namespace sc::app {
namespace {

// Where a point is on the screen: its direction from the eye in the camera's frame, divided by
// its depth (the same for both projections' u and v up to their scale, which zoomAbout scales
// with the view for an orthographic camera).
glm::dvec2 screenOf(const Camera& c, const glm::dvec3& p) {
  const glm::dvec3 f = glm::normalize(c.target - c.eye), r = glm::normalize(glm::cross(f, c.up)), u = glm::cross(r, f);
  const glm::dvec3 d = p - c.eye;
  if (c.projection == Projection::Orthographic) return glm::dvec2(glm::dot(d, r), glm::dot(d, u)) / c.orthoHeight;
  return glm::dvec2(glm::dot(d, r), glm::dot(d, u)) / glm::dot(d, f);
}

// The wheel toward a point keeps it where it is on the screen, down to 10^-7 of the ball and back
// (the viewer's zoom toward the surface under the cursor), for both projections; the ball and
// the view shrink about it, and the way back out restores the first view.
TEST(OrbitCamera, ZoomAboutAPointKeepsItWhereItIs) {
  for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    Camera start;
    start.projection = projection;
    start.eye = {1.9, 1.3, 2.6};
    start.target = {0.3, 0.2, 0.1};
    start.orthoHeight = 3.0;
    OrbitCamera orbit;
    orbit.reset(start, 1.4, {0.0, 0.0, 0.0});
    const glm::dvec3 point(-0.21, 0.05, 0.17);
    const glm::dvec2 before = screenOf(orbit.camera(), point);
    for (int i = 0; i < 16; ++i) orbit.zoomAbout(point, 10.0);
    EXPECT_NEAR(orbit.clipRadius(), 1.4 * std::pow(0.9, 160), 1e-18);
    EXPECT_LT(glm::length(orbit.clipCenter() - point), 1e-7 * 1.4);
    const glm::dvec2 deep = screenOf(orbit.camera(), point);
    EXPECT_NEAR(deep.x, before.x, 1e-9);
    EXPECT_NEAR(deep.y, before.y, 1e-9);
    // Back out: the same view, within what double holds of the offsets at the bottom (~3e-8
    // from the point, to ~1e-16: times 2e7 on the way back, ~1e-9; measured 4e-10).
    for (int i = 0; i < 16; ++i) orbit.zoomAbout(point, -10.0);
    EXPECT_NEAR(orbit.clipRadius(), 1.4, 1e-12);
    EXPECT_LT(glm::length(orbit.camera().eye - start.eye), 1e-8);
    EXPECT_LT(glm::length(orbit.clipCenter()), 1e-8);
  }
}

// The orbit starts from the scene's own camera, whatever its up: a z-up scene (the Villarceau
// scene, SURFER's files) opened turned on its side while the orbit's up was always +y (the web
// page drew 35% of its pixels unlike `surfcast render`). A drag then turns about that up.
TEST(OrbitCamera, StartsFromTheScenesCameraWhateverItsUp) {
  for (const glm::dvec3 up : {glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1), glm::dvec3(0.3, -0.2, 0.9)}) {
    Camera start;
    start.eye = {2.2, -5.0, 3.3};
    start.target = {0.1, 0.2, -0.3};
    start.up = up;
    OrbitCamera orbit;
    orbit.reset(start, 1.7, {0.0, 0.0, 0.0});
    const Camera c = orbit.camera();
    EXPECT_LT(glm::length(c.eye - start.eye), 1e-12);
    EXPECT_LT(glm::length(c.target - start.target), 1e-15);
    EXPECT_LT(glm::length(c.up - glm::normalize(up)), 1e-15);
    orbit.rotate(40.0, 0.0, 100); // about up: the eye's height along it stays
    const Camera turned = orbit.camera();
    EXPECT_GT(glm::length(turned.eye - start.eye), 0.1);
    EXPECT_NEAR(glm::dot(turned.eye - turned.target, glm::normalize(up)),
                glm::dot(start.eye - start.target, glm::normalize(up)), 1e-12);
  }
}

// The scene as the orbit shows it (the viewer's and the web page's): a box clip keeps its shape
// and scales about the orbit's centre with the ball (the viewer made every box a cube of the
// ball's radius before).
TEST(OrbitCamera, TheViewedSceneScalesABoxClipWithTheBall) {
  Scene scene;
  scene.clip.shape = ClipShape::Box;
  scene.clip.radius = 2.0;
  scene.clip.halfExtent = {2.0, 1.0, 0.5};
  OrbitCamera orbit;
  orbit.reset(scene.effectiveCamera(), scene.clip.radius, scene.clip.center);
  EXPECT_EQ(viewedScene(scene, orbit).clip.halfExtent, scene.clip.halfExtent);
  orbit.zoomAbout({0.5, 0.0, 0.0}, 5.0);
  const Scene viewed = viewedScene(scene, orbit);
  const double scale = orbit.clipRadius() / scene.clip.radius;
  EXPECT_LT(scale, 0.7);
  EXPECT_DOUBLE_EQ(viewed.clip.radius, orbit.clipRadius());
  EXPECT_LT(glm::length(viewed.clip.halfExtent - scene.clip.halfExtent * scale), 1e-15);
  EXPECT_LT(glm::length(viewed.clip.center - orbit.clipCenter()), 1e-15);
  EXPECT_LT(glm::length(viewed.effectiveCamera().eye - orbit.camera().eye), 1e-15);
}

} // namespace
} // namespace sc::app
