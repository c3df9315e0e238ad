// surf's script language (core/surf_script.h): Singular's plot() script as it writes it, the
// language's statements, surf's view, and errors that name their line. The pictures against
// surf-alggeo's own: tests/surf_test.sh.
#include "core/dither.h"
#include "core/expr/polynomial.h"
#include "core/plane_curve.h"
#include "core/shading.h"
#include "core/surf_script.h"
#include "core/surf_tokens.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace sc {
namespace {

// Singular 4.3.1's surf.lib plot() for x^2 y^2 + x^2 z^2 + y^2 z^2 − 17 x y z, verbatim.
const char* kSingularScript = R"(root_finder=d_chain_bisection;epsilon=0.0000000001;iterations=20000;
width=500; height=500; set_size; do_background=yes; background_red=255; background_green=255; background_blue=255;
rot_x=0.14; rot_y=-0.3;
surface=
x^2*y^2+x^2*z^2+y^2*z^2-17*x*y*z
;
draw_surface;
color_file_format = jpg;
filename = "/tmp/surf.jpg";
save_color_image;
)";

// The displayed polynomial at p: f(T^-1 p), evaluated from the scene's formula.
double displayed(const Scene& s, double x, double y, double z) {
  return expr::evaluateTree(expr::compileFormula(s.formula, {}).folded, x, y, z);
}

TEST(SurfScript, SingularsPlotScriptSavesOneImageInSurfsView) {
  const std::vector<SurfImage> images = runSurfScript(kSingularScript, "/tmp/surf1234");
  ASSERT_EQ(images.size(), 1u);
  const SurfImage& image = images[0];
  EXPECT_EQ(image.width, 500);
  EXPECT_EQ(image.height, 500);
  EXPECT_EQ(image.filename, "/tmp/surf.jpg");
  EXPECT_EQ(image.format, "jpg");
  EXPECT_EQ(image.line, 10);
  const Scene& s = image.scene;
  EXPECT_EQ(s.shading.background, glm::dvec4(1.0));
  EXPECT_EQ(s.clip.shape, ClipShape::Sphere);
  EXPECT_EQ(s.clip.radius, 10.0);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->projection, Projection::Orthographic);
  EXPECT_EQ(s.camera->orthoHeight, 20.0);
  // surf's default colours: outside (123, 104, 238), inside (230, 180, 30).
  EXPECT_NEAR(s.shading.front.color.r, 123.0 / 255.0, 1e-12);
  EXPECT_NEAR(s.shading.back.color.g, 180.0 / 255.0, 1e-12);
  // The surface is rotated about y by +0.3 (surf's rot_y turns the other way), then about x by
  // 0.14: the displayed g(p) = f(R^-1 p), R = R_x(0.14) R_y(0.3).
  const auto f = [](double x, double y, double z) { return x * x * y * y + x * x * z * z + y * y * z * z - 17 * x * y * z; };
  const double cx = std::cos(0.14), sx = std::sin(0.14), cy = std::cos(0.3), sy = std::sin(0.3);
  for (const auto& p : {glm::dvec3(1, 2, 3), glm::dvec3(-2, 0.5, 1), glm::dvec3(0.3, -4, 2)}) {
    // R^-1 p = R_y(-0.3) R_x(-0.14) p.
    const glm::dvec3 a(p.x, cx * p.y + sx * p.z, -sx * p.y + cx * p.z);
    const glm::dvec3 b(cy * a.x - sy * a.z, a.y, sy * a.x + cy * a.z);
    EXPECT_NEAR(displayed(s, p.x, p.y, p.z), f(b.x, b.y, b.z), 1e-9 * (1 + std::fabs(f(b.x, b.y, b.z))));
  }
}

TEST(SurfScript, DeclarationsArithmeticRotateAndGotoRun) {
  const char* script = R"(
    // a loop that saves three images, as surf's animations do
    int i = 0;
    double Pi = 2*arccos(0);
    poly p = x^2 + y^2 + z^2 - 9;
    poly q = rotate(x - 1, Pi/2, zAxis);   /* x - 1 turned a quarter about z: y - 1 */
    string base = "frame";
    width = 64; height = 32;
    loop:
      surface = p;
      surface2 = q;
      surface2_red = 255;
      draw_surface;
      filename = base + itostr(i) + ".png";
      save_color_image;
      i = i + 1;
    if (i < 3) goto loop;
  )";
  const std::vector<SurfImage> images = runSurfScript(script, "loop.pic");
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[2].filename, "frame2.png");
  EXPECT_EQ(images[0].width, 64);
  const Scene& s = images[0].scene;
  ASSERT_EQ(s.moreSurfaces.size(), 1u);
  EXPECT_NEAR(s.moreSurfaces[0].front.color.r, 1.0, 1e-12);
  // The shorter side (the height here) spans [-10, 10].
  EXPECT_EQ(s.camera->orthoHeight, 20.0);
  // q(p) = (x - 1)(R^-1 p) with R the quarter turn about z: R^-1 (x, y) = (y, -x), so q = y - 1.
  const double q = expr::evaluateTree(expr::compileFormula(s.moreSurfaces[0].formula, {}).folded, 0.25, 3.0, -2.0);
  EXPECT_NEAR(q, 2.0, 1e-12);
  EXPECT_NEAR(displayed(s, 1.0, 2.0, 2.0), 0.0, 1e-12);
}

// diff(p, x | y | z), as cubic_co.pic uses it: the partials of a product and a power, checked
// at points against the closed forms; a constant's derivative is 0; Euler's identity for a
// homogeneous cubic (3u = x u_x + y u_y + z u_z) holds exactly on integers.
TEST(SurfScript, DiffGivesThePartialDerivatives) {
  const char* script = R"(
    poly p = (x - 2*y)^3 * (z + 1) + 1/2*x*y*z;
    surface = diff(p, x);
    surface2 = diff(p, z);
    poly u = x^3 + 2*x*y*z - 5*y^2*z;
    surface3 = 3*u - x*diff(u,x) - y*diff(u,y) - z*diff(u,z) + x - 1;
    surface4 = diff(diff(p, y), y) + diff(7, x) + diff(z^2, x) + x;
    draw_surface;
  )";
  const std::vector<SurfImage> images = runSurfScript(script, "diff.pic", "diff.png");
  ASSERT_EQ(images.size(), 1u);
  const Scene& s = images[0].scene;
  ASSERT_EQ(s.moreSurfaces.size(), 3u);
  const auto at = [](const std::string& f, double x, double y, double z) {
    return expr::evaluateTree(expr::compileFormula(f, {}).folded, x, y, z);
  };
  for (const auto& q : {glm::dvec3(1, 2, 3), glm::dvec3(-0.5, 0.25, 2), glm::dvec3(3, -1, -2)}) {
    const double x = q.x, y = q.y, z = q.z, a = x - 2 * y;
    EXPECT_NEAR(at(s.formula, x, y, z), 3 * a * a * (z + 1) + 0.5 * y * z, 1e-12 * (1 + std::fabs(a * a * z)));
    EXPECT_NEAR(at(s.moreSurfaces[0].formula, x, y, z), a * a * a + 0.5 * x * y, 1e-12 * (1 + std::fabs(a * a * a)));
    EXPECT_EQ(at(s.moreSurfaces[1].formula, x, y, z), x - 1);
    EXPECT_NEAR(at(s.moreSurfaces[2].formula, x, y, z), 24 * a * (z + 1) + x, 1e-12 * (1 + std::fabs(a * z)));
  }
}

// A polynomial built up from others is rendered expanded where that is far shorter
// (compactText): the same values, and short texts stay as written.
TEST(SurfScript, ALongPolynomialIsRenderedExpanded) {
  std::string script = "poly p = x - y + 1;\npoly q = p;\nint i = 0;\nl:\nq = q*p - q*p + q + z;\ni = i + 1;\n"
                       "if (i < 7) goto l;\nsurface = q*q - 2;\ndraw_surface;\n";
  const Scene s = runSurfScript(script, "long.pic", "long.png").at(0).scene;
  EXPECT_LT(s.formula.size(), 400u) << s.formula.substr(0, 200);
  // q = p + 7 z after the loop (a text of 4^7 copies of p): the surface is (x - y + 1 + 7 z)^2 - 2.
  for (const auto& q : {glm::dvec3(1, 2, 3), glm::dvec3(-0.5, 0.25, 2)}) {
    const double v = q.x - q.y + 1 + 7 * q.z;
    EXPECT_NEAR(displayed(s, q.x, q.y, q.z), v * v - 2, 1e-12 * v * v);
  }
  const std::string shortText = "(x-y)*(x+y)";
  EXPECT_EQ(compactText(shortText), shortText);
}

// surf's look (core/surf_look.h): its defaults, a light and a material set by the script, and
// the shading they give (core/shading.h) at a point against the closed form: a point light's
// direction from the hit, highlights seen from the spectator, the depth cue's ramp.
TEST(SurfScript, SurfsLightsMaterialsAndDepthCue) {
  const char* script = "light5_vol=100; light5_red=255; light5_green=0; light5_blue=0; light3_vol=0;\n"
                       "smoothness=40; illumination=ambient_light+diffuse_light+reflected_light;\n"
                       "surface=x^2+y^2+z^2-81;\ndraw_surface;\n";
  const Scene s = runSurfScript(script, "look.pic", "look.png").at(0).scene;
  ASSERT_TRUE(s.camera);
  const double eyeZ = s.camera->eye.z;
  ASSERT_EQ(s.shading.lights.size(), 3u); // light 1 (50), light 5 (100, red), light 8 (30)
  const Light& l5 = s.shading.lights[1];
  EXPECT_TRUE(l5.point);
  EXPECT_EQ(l5.position, glm::dvec3(0.0, 0.0, 100.0 - eyeZ)); // light 5: the grid's centre
  EXPECT_EQ(l5.color, glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(s.shading.lights[0].color, glm::dvec3(0.5));
  EXPECT_EQ(s.shading.lights[2].position, glm::dvec3(0.0, -100.0, 100.0 - eyeZ));
  EXPECT_EQ(s.shading.front.ambient, 0.25);
  EXPECT_EQ(s.shading.front.diffuse, 0.6);
  EXPECT_EQ(s.shading.front.specular, 0.7);
  EXPECT_EQ(s.shading.front.shininess, 40.0);
  EXPECT_EQ(s.shading.back.shininess, 40.0);
  EXPECT_NEAR(s.shading.back.color.r, 230.0 / 255.0, 1e-15);
  EXPECT_TRUE(s.shading.highlightsFromPoint);
  EXPECT_EQ(s.shading.highlightPoint, glm::dvec3(0.0, 0.0, 25.0 - eyeZ));
  // The cue: whole at z = 1.3 and above, black at z = -14, linear between (axial = eyeZ - z).
  EXPECT_EQ(depthCue(s.shading, eyeZ - 2.0), 1.0);
  EXPECT_NEAR(depthCue(s.shading, eyeZ + 14.0), 0.0, 1e-15);
  EXPECT_NEAR(depthCue(s.shading, eyeZ - (1.3 - 14.0) / 2.0), 0.5, 1e-12);
  // The sphere's point p = (0, 0, 9) seen from the front: n = (0, 0, 1), each light's
  // direction from p, highlights toward (0, 0, 25), times the cue (1 at z = 9).
  const CameraFrame frame{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, eyeZ}};
  const glm::dvec3 p(0.0, 0.0, 9.0), n(0.0, 0.0, 1.0), v(0.0, 0.0, 1.0);
  glm::dvec3 expected = s.shading.front.ambient * s.shading.front.color;
  for (const Light& light : s.shading.lights) {
    const glm::dvec3 l = glm::normalize(worldPoint(light.position, frame) - p), h = glm::normalize(l + v);
    expected += light.color * (0.6 * glm::dot(n, l) * s.shading.front.color + 0.7 * std::pow(glm::dot(n, h), 40.0));
  }
  const glm::dvec3 got = shadeHit(s.shading, frame, 2.0 * p, v, p);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], std::min(expected[c], 1.0), 1e-12) << c;
  // Off the axis the spectator matters: at (3, 0, sqrt(72)) the highlight direction is toward
  // (0, 0, 25), not along the ray (0, 0, 1).
  const glm::dvec3 q(3.0, 0.0, std::sqrt(72.0));
  ShadingModel alongRay = s.shading;
  alongRay.highlightsFromPoint = false;
  EXPECT_GT(glm::length(shadeHit(s.shading, frame, q, v, q) - shadeHit(alongRay, frame, q, v, q)), 1e-3);
}

// surf's quirks, which its scripts depend on (measured on surf-alggeo, tests/surf_test.sh):
// the signs bind tighter than ^ (-x^2 is (-x)^2), ^ is left-associative (2^3^2 is 64), yes is
// 0 and no is 1, and a yes/no global is on where it is yes (do_background = no: black).
TEST(SurfScript, SurfsQuirksAreKept) {
  const char* script = R"(
    double a = 2^3^2;
    double b = 10*yes + 100*no;
    surface = -x^2 - y^2 + a*z;
    background_red = 255; do_background = no;
    draw_surface;
  )";
  const Scene s = runSurfScript(script, "quirks.pic", "quirks.png").at(0).scene;
  // -x^2 - y^2 + 64 z: (-x)^2 - (y^2) + 64 z.
  EXPECT_NEAR(displayed(s, 2.0, 1.0, 0.5), 4.0 - 1.0 + 32.0, 1e-12);
  EXPECT_EQ(s.shading.background, glm::dvec4(0.0, 0.0, 0.0, 1.0));
  const Scene t = runSurfScript("double b = 10*yes + 100*no;\nsurface = x - b;\ndraw_surface;\n", "q.pic", "q.png")
                      .at(0)
                      .scene;
  EXPECT_NEAR(displayed(t, 100.0, 0.0, 0.0), 0.0, 1e-12);
  const Scene u = runSurfScript("background_red = 255;\nsurface = x;\ndraw_surface;\n", "q.pic", "q.png").at(0).scene;
  EXPECT_EQ(u.shading.background.r, 1.0); // do_background is yes by default
  EXPECT_EQ(u.shading.cueFar > u.shading.cueNear, true);
  const Scene v = runSurfScript("depth_cueing = no;\nsurface = x;\ndraw_surface;\n", "q.pic", "q.png").at(0).scene;
  EXPECT_FALSE(v.shading.depthCued());
  // antialiasing N: N x N samples a pixel (1 by default, at most 8).
  EXPECT_EQ(runSurfScript("surface = x;\ndraw_surface;\n", "q.pic", "q.png").at(0).antialiasing, 1);
  EXPECT_EQ(runSurfScript("antialiasing = 4;\nsurface = x;\ndraw_surface;\n", "q.pic", "q.png").at(0).antialiasing, 4);
  EXPECT_EQ(runSurfScript("antialiasing = 50;\nsurface = x;\ndraw_surface;\n", "q.pic", "q.png").at(0).antialiasing, 8);
}

TEST(SurfScript, ViewCentralPerspectiveScaleOriginAndOrder) {
  const char* script = R"(
    width = 200; height = 400;
    perspective = central; spec_z = 40;
    scale_y = 2; origin_x = 3;
    surface = x^2 + y^2 + z^2 - 1;
    draw_surface;
    filename = "a.png"; save_color_image;
    first = scale; second = rotate; third = translate;
    draw_surface;
    filename = "b.png"; save_color_image;
  )";
  const std::vector<SurfImage> images = runSurfScript(script, "view.pic");
  ASSERT_EQ(images.size(), 2u);
  const Camera& c = *images[0].scene.camera;
  EXPECT_EQ(c.projection, Projection::Perspective);
  EXPECT_EQ(c.eye, glm::dvec3(0, 0, 40));
  // The width (the shorter side) spans [-10, 10] at the origin, so the height [-20, 20].
  EXPECT_NEAR(std::tan(c.fovYDegrees * M_PI / 360.0) * 40.0, 20.0, 1e-9);
  // Translate first, then scale (divide y by 2): the displayed sphere is centred at (3, 0, 0),
  // with half its height: g(p) = f((p − o) S), S = diag(1, 2, 1).
  EXPECT_NEAR(displayed(images[0].scene, 3.0, 0.5, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(displayed(images[0].scene, 4.0, 0.0, 0.0), 0.0, 1e-12);
  // Scale first, then translate: the same here (no rotation), since the origin is translated
  // after: g(p) = f((p − o) S) again.
  EXPECT_NEAR(displayed(images[1].scene, 3.0, 0.5, 0.0), 0.0, 1e-12);
}

TEST(SurfScript, ErrorsNameTheLine) {
  const auto lineOf = [](const char* script) {
    try {
      runSurfScript(script, "bad.pic");
    } catch (const SurfScriptError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.pic:", 0), 0u) << e.what();
      return e.line();
    }
    ADD_FAILURE() << "no error for: " << script;
    return -1;
  };
  EXPECT_EQ(lineOf("surface = x^2 + y^2 - 1;\ndraw_curve;\n"), 2);        // no curve given
  EXPECT_EQ(lineOf("surface = x;\ndraw_surface;\ncut_with_plane;\n"), 3); // no plane given
  EXPECT_EQ(lineOf("plane = x;\ncut_with_plane;\n"), 2);                 // nothing drawn
  EXPECT_EQ(lineOf("surface = x;\ndraw_surface;\nsave_dithered_image;\n"), 3); // not yet
  EXPECT_EQ(lineOf("width = 100;\n\nsurface = x^2 + ;\n"), 3);            // a missing operand
  EXPECT_EQ(lineOf("double a = 1\nsurface = x;\n"), 2);                   // a missing semicolon
  EXPECT_EQ(lineOf("surface = x;\ndraw_surface;\nsave_color_image;\n"), 3); // no filename
  EXPECT_EQ(lineOf("surface = x;\ndraw_surface;\nfilename=\"| rasttopnm\";\nsave_color_image;\n"), 4);
  EXPECT_EQ(lineOf("poly p = x^0.5;\n"), 1);                              // not a polynomial
  EXPECT_EQ(lineOf("double d = foo(2);\n"), 1);                           // no such function
  EXPECT_EQ(lineOf("save_color_image;\n"), 1);                            // nothing drawn
  EXPECT_EQ(lineOf("a:\nif (1) goto a;\n"), 2);                           // runs forever
  EXPECT_EQ(lineOf("surface = x;\nfilename = \"a.png\";\na:\ndraw_surface;\nsave_color_image;\nif (1) goto a;\n"), 4);
  EXPECT_EQ(lineOf("/* never closed\nsurface = x;\n"), 1);
  EXPECT_EQ(lineOf("poly p = x;\nl:\np = p * p + 1;\nif (1) goto l;\n"), 3); // outgrows memory
  EXPECT_EQ(lineOf(("\ndouble d = " + std::string(100000, '(') + "1;\n").c_str()), 2); // the stack
  EXPECT_EQ(lineOf(("\ndouble d = " + std::string(100000, '-') + "1;\n").c_str()), 2);
  std::string calls = "\ndouble d = ";
  for (int i = 0; i < 100000; ++i) calls += "sqrt(";
  EXPECT_EQ(lineOf((calls + "1;\n").c_str()), 2);
  EXPECT_EQ(lineOf("clip = cylinder_xaxis;\nsurface = x;\ndraw_surface;\n"), 3);
  EXPECT_EQ(lineOf("width = 1e300;\nsurface = x;\ndraw_surface;\n"), 3);
  EXPECT_EQ(lineOf("string s = itostr(1e300);\n"), 1);
  EXPECT_EQ(lineOf("\npoly p = diff(x^2, w);\n"), 2); // not a variable
}

TEST(SurfScript, ADrawingNeverSavedGoesToTheGivenFile) {
  const std::vector<SurfImage> images = runSurfScript("surface = x^2+y^2+z^2-25;\ndraw_surface;\n", "s.pic", "s.png");
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].filename, "s.png");
  EXPECT_EQ(images[0].line, 2);
  EXPECT_TRUE(runSurfScript("surface = x;\n", "t.pic", "t.png").empty()); // nothing drawn, nothing saved
}

} // namespace
} // namespace sc

namespace sc {
namespace {

// Singular's plot() of a plane curve (a ring in x and y), verbatim.
const char* kSingularCurve = R"(clip=none;
width=500; height=500; set_size; do_background=yes;
               background_red=255; background_green=255;
               background_blue=255;
root_finder=d_chain_bisection;epsilon=0.0000000001;iterations=20000;
curve_green=0; curve_blue=0; curve_width=1.5;
curve=
1/2*x^3+x^2-y^2
;
draw_curve;
color_file_format = jpg;
filename = "/tmp/surf.jpg";
save_color_image;
)";

TEST(SurfScript, SingularsCurvePlotIsARedLineOnWhite) {
  const std::vector<SurfImage> images = runSurfScript(kSingularCurve, "/tmp/surf99");
  ASSERT_EQ(images.size(), 1u);
  const SurfImage& image = images[0];
  EXPECT_EQ(image.curveWidth, 1.5);
  EXPECT_EQ(image.curveColor, glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(image.scene.shading.background, glm::dvec4(1.0));
  const expr::Tree f = expr::compileFormula(image.curveFormula, {}).folded;
  EXPECT_EQ(expr::evaluateTree(f, -2.0, 0.0, 0.0), 0.0); // the loop's far end, (-2, 0)
  EXPECT_EQ(expr::evaluateTree(f, 0.0, 0.0, 0.0), 0.0);  // the node
  EXPECT_EQ(expr::evaluateTree(f, 2.0, 1.0, 0.0), 7.0);  // 4 + 4 - 1
}

// The circle of radius 5 at 100x100 (a pixel 0.2 wide): a pixel is ink exactly where the square
// of side (π / 4) width pixels about its centre meets the circle, i.e. where the circle's radius lies
// between the square's least and greatest distance from the origin. Every pixel decided, and
// each as that says.
TEST(PlaneCurve, EveryPixelOfACircleIsDecidedAsTheGeometrySays) {
  const expr::Tree f = expr::compileFormula("x^2+y^2-25", {}).folded;
  const PlaneView view{-10.0, 10.0, 0.2};
  const double width = 1.5;
  const CurveRaster raster = rasterizePlaneCurve(f, view, 100, 100, width);
  EXPECT_EQ(raster.undecided, 0);
  const double r = 0.5 * (M_PI / 4.0) * width * view.unit;
  int ink = 0, wrong = 0, borderline = 0;
  for (int q = 0; q < 100; ++q)
    for (int p = 0; p < 100; ++p) {
      const double cx = view.x0 + (p + 0.5) * view.unit, cy = view.y0 - (q + 0.5) * view.unit;
      const double nx = std::max(0.0, std::fabs(cx) - r), ny = std::max(0.0, std::fabs(cy) - r);
      const double near = std::hypot(nx, ny), far = std::hypot(std::fabs(cx) + r, std::fabs(cy) + r);
      const bool meets = near <= 5.0 && 5.0 <= far;
      // A square touching the circle within 1e-9 may go either way (the decision is certain
      // only beyond the rounding).
      if (std::fabs(near - 5.0) < 1e-9 || std::fabs(far - 5.0) < 1e-9) ++borderline;
      else wrong += (raster.ink[static_cast<std::size_t>(q) * 100 + p] != 0) != meets;
      ink += raster.ink[static_cast<std::size_t>(q) * 100 + p];
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(ink, 200); // a ring ~1.5 pixels wide, 2 pi 25 pixels long
}

// x^2 + y^2 = 0 is one real point, the corner of four pixels: no sign change anywhere, so those
// whose squares hold it (width 3: a square 2.4 pixels wide) are undecided (drawn, and counted),
// and the rest background; z in a curve is refused.
TEST(PlaneCurve, AnIsolatedPointIsUndecidedNotDroppedAndZIsRefused) {
  const CurveRaster raster =
      rasterizePlaneCurve(expr::compileFormula("x^2+y^2", {}).folded, PlaneView{-10.0, 10.0, 0.2}, 100, 100, 3.0);
  EXPECT_GE(raster.undecided, 1);
  EXPECT_LE(raster.undecided, 9);
  long long ink = 0;
  for (std::uint8_t v : raster.ink) ink += v;
  EXPECT_EQ(ink, raster.undecided);
  EXPECT_EQ(raster.ink[49 * 100 + 49] + raster.ink[50 * 100 + 50], 2);
  EXPECT_THROW(rasterizePlaneCurve(expr::compileFormula("x+z", {}).folded, PlaneView{}, 8, 8, 1.0),
               std::invalid_argument);
}

} // namespace
} // namespace sc

namespace sc {
namespace {

// surf's dithering (core/dither.h): a grey's share of white dots is the grey (error diffusion
// to within its last row's error, the dispersed dot exactly on its 8x8 tiles), the background
// becomes paper, and dot diffusion is refused.
TEST(Dither, DotsKeepTheGreyAndTheBackgroundIsPaper) {
  Image grey(64, 64, 4);
  for (std::size_t i = 0; i < grey.pixels.size(); i += 4) {
    grey.pixels[i] = grey.pixels[i + 1] = grey.pixels[i + 2] = 0.3f;
    grey.pixels[i + 3] = 1.0f;
  }
  const auto whiteShare = [](const Bilevel& b) {
    double n = 0;
    for (std::uint8_t w : b.white) n += w;
    return n / static_cast<double>(b.white.size());
  };
  for (int method : {0, 1, 2, 3, 4}) {
    DitherOptions o;
    o.method = method;
    o.gamma = 1.0;
    const Bilevel b = dither(grey, o);
    ASSERT_EQ(b.width, 64);
    EXPECT_NEAR(whiteShare(b), 0.3, method >= 3 ? 1.0 / 16 : 0.01) << method;
  }
  DitherOptions dispersed;
  dispersed.method = 4;
  dispersed.gamma = 1.0;
  Image half = grey;
  for (std::size_t i = 0; i < half.pixels.size(); i += 4) half.pixels[i] = half.pixels[i + 1] = half.pixels[i + 2] = 0.5f;
  EXPECT_EQ(whiteShare(dither(half, dispersed)), 0.5);
  // Each 2x2 block of the 0.5 grey holds two white dots on a diagonal (a dispersed pattern).
  const Bilevel d = dither(half, dispersed);
  EXPECT_EQ(d.white[0] + d.white[1] + d.white[64] + d.white[65], 2);
  EXPECT_EQ(d.white[0], d.white[65]);
  // The background colour becomes white paper.
  DitherOptions paper;
  for (float& c : paper.backgroundColor) c = 0.3f;
  EXPECT_EQ(whiteShare(dither(grey, paper)), 1.0);
  DitherOptions diffusion;
  diffusion.method = 5;
  EXPECT_THROW(dither(grey, diffusion), std::invalid_argument);
}

} // namespace
} // namespace sc
