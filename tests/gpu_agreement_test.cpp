// The default GPU renderer (certified float, core/certified_root.h) against the CPU renderer
// (certified double, redone in double-double) on every gallery surface at 256x256, through a
// real headless GL context (EGL on Mesa llvmpipe in CI; an NVIDIA EGL device on a GPU server).
// Criteria ("Exact pictures without doubles" §5), on every surface, with no exemption:
// hit/miss agreement on >= 99.9% of pixels, and on >= 99.9% of the pixels both hit, world
// positions within 1e-3 of the clip radius. ctest runs it twice: as is, and with fp64 hidden
// (MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64: GL 3.3 on llvmpipe).
// No context is a failure, never a skip: a GL test that does not run is not a passing test.
#include "core/camera.h"
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "gl/gl_api.h"
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"
#include "support/gallery.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace sc {
namespace {

constexpr int kSize = 256;
// What remains beyond certification: a root within δ (~2.6e-4 R) of the true one; pixels
// whose centre ray grazes the surface, where the two renderers' float and double
// clip intervals (rounded differently) disagree on a hit within 1e-7 of the clip boundary.
constexpr double kMinHitAgreement = 0.999;
constexpr double kMinPositionAgreement = 0.999;
constexpr double kPositionTolerance = 1e-3; // of the clip radius
// Colors, where both renderers agree on hit or miss: the same two-sided Blinn-Phong, in double
// on the CPU and in float on the GPU, at roots within δ of each other. With fp64 the GPU's
// normal comes from double coefficients: measured 99.995% within 2/255 (kreisel, max 0.015).
// Without it the normal is contracted in float, and its error grows as |∇f| shrinks: measured
// 99.64% on sarti-dodecic (max 0.38, at its nodes), 99.99% on vielesing-nonic. The certified
// path certifies the root, not yet the normal (the repaired rays' gradient is the CPU's, but
// shade.frag recomputes one component in float): an open defect, not a tolerance to grow.
constexpr double kColorTolerance = 2.0 / 255.0;
constexpr double kMinColorAgreementDouble = 0.999;
constexpr double kMinColorAgreementFloat = 0.995;

struct Agreement {
  int pixels = 0, gpuHits = 0, cpuHits = 0, agree = 0, both = 0, close = 0;
  int colorClose = 0; // of the pixels where both agree on hit or miss
  double maxErr = 0;
  double maxColor = 0;                // largest channel difference of the colors where both agree
  double repaired = 0, undecided = 0; // the GPU's certified path
  double hitMiss() const { return static_cast<double>(agree) / pixels; }
  double positions() const { return both ? static_cast<double>(close) / both : 1.0; }
  double colors() const { return agree ? static_cast<double>(colorClose) / agree : 1.0; }
};

// Both renderers on one request (with surface buffers); positions relative to radius.
Agreement compare(GpuRenderer& gpu, CpuRenderer& cpu, const RenderRequest& req, double radius,
                  const std::string& what) {
  const RenderResult g = gpu.render(req);
  const RenderResult c = cpu.render(req);
  EXPECT_EQ(gl::checkError("the gallery render"), "") << what;
  Agreement a;
  a.pixels = req.width * req.height;
  a.repaired = g.stats.repairedFraction();
  a.undecided = g.stats.undecidedFraction();
  for (int q = 0; q < req.height; ++q)
    for (int p = 0; p < req.width; ++p) {
      const bool hg = g.surface.hit(p, q), hc = c.surface.hit(p, q);
      a.gpuHits += hg;
      a.cpuHits += hc;
      a.agree += hg == hc;
      if (hg != hc) continue;
      double color = 0.0;
      for (int ch = 0; ch < 4; ++ch)
        color = std::max(color, static_cast<double>(std::fabs(g.color.at(p, q)[ch] - c.color.at(p, q)[ch])));
      a.maxColor = std::max(a.maxColor, color);
      a.colorClose += color <= kColorTolerance;
      if (!hg) continue;
      ++a.both;
      const std::size_t i = 3 * (static_cast<std::size_t>(q) * req.width + p);
      const glm::dvec3 pg(g.surface.position[i], g.surface.position[i + 1], g.surface.position[i + 2]);
      const glm::dvec3 pc(c.surface.position[i], c.surface.position[i + 1], c.surface.position[i + 2]);
      const double err = glm::length(pg - pc) / radius;
      a.maxErr = std::max(a.maxErr, err);
      a.close += err <= kPositionTolerance;
    }
  return a;
}

Agreement compare(GpuRenderer& gpu, CpuRenderer& cpu, const Scene& scene, int& degree) {
  const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
  degree = bound.degree;
  const expr::Tape tape(bound.folded);
  RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
  req.shading = scene.shading; // the scene's lights and materials, as the images show them
  test::LayeredSurfaces surfaces; // several or translucent surfaces: the compositing paths, first crossings
  surfaces.addTo(scene, req);
  degree = req.degree;
  return compare(gpu, cpu, req, scene.clip.radius, scene.name);
}

TEST(GpuAgreement, GpuMatchesCpuOnTheGallery) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  std::printf("GL: %s via %s, GL major version %d\n", platform::rendererString().c_str(), context->backend().c_str(),
              major);
  // GpuAgreement.GalleryOnGles: the web build's programs, on an ES context for certain.
  if (const char* env = std::getenv("SURFCAST_GL"); env && std::string(env) == "egl-es") {
    ASSERT_TRUE(gl::gl.es);
  }
  GpuRenderer gpu;
  ASSERT_TRUE(gpu.certified());
  CpuRenderer cpu;
  std::printf("%-24s %3s %7s %7s %9s %10s %11s %9s %9s %9s %9s\n", "surface", "deg", "gpu", "cpu", "hit/miss",
              "pos<1e-3R", "max err/R", "color", "max color", "repaired", "undecided");
  int surfaces = 0;
  for (const Scene& scene : test::loadGallery()) {
    int degree = 0;
    const Agreement a = compare(gpu, cpu, scene, degree);
    std::printf("%-24s %3d %7d %7d %8.3f%% %9.3f%% %11.2e %8.3f%% %9.4f %8.3f%% %8.4f%%\n", scene.name.c_str(), degree,
                a.gpuHits, a.cpuHits, 100 * a.hitMiss(), 100 * a.positions(), a.maxErr, 100 * a.colors(), a.maxColor,
                100 * a.repaired, 100 * a.undecided);
    std::fflush(stdout);
    EXPECT_GE(a.hitMiss(), kMinHitAgreement) << scene.name;
    EXPECT_GE(a.positions(), kMinPositionAgreement) << scene.name << " (max " << a.maxErr << " R)";
    EXPECT_GE(a.colors(), gpu.usesDouble(degree) ? kMinColorAgreementDouble : kMinColorAgreementFloat)
        << scene.name << " (max color difference " << a.maxColor << ")";
    EXPECT_GT(a.cpuHits, 0) << scene.name;
    ++surfaces;
  }
  EXPECT_EQ(surfaces, 55);
}

// The root pass covers only the clip volume's outline (core/clip_outline.h): with every clip
// shape, both projections, a wide image and the eye inside the clip sphere, no pixel the CPU
// renderer hits is lost, in float (the torus) and in double (Sarti's dodecic). And with the
// hierarchical frustum form's tiles (core/tile_ranges.h), zoomed out so that some are empty.
TEST(GpuAgreement, EveryClipShapeAndProjection) {
  const auto context = platform::createHeadlessContext();
  GpuRenderer gpu;
  CpuRenderer cpu;
  int cases = 0;
  for (const Scene& scene : test::loadGallery()) {
    if (scene.name != "torus" && scene.name != "sarti-dodecic") continue;
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    for (const char* view : {"perspective", "orthographic", "box", "no clip", "eye inside", "tiles"}) {
      RenderRequest req = test::galleryRequest(scene, tape, bound.degree, 96);
      req.width = 160; // wide: the outline's aspect
      const std::string v = view;
      if (v == "box") {
        req.clip.shape = ClipShape::Box;
        req.clip.halfExtent = glm::dvec3(0.6 * scene.clip.radius, 0.4 * scene.clip.radius, 0.5 * scene.clip.radius);
      }
      if (v == "no clip") req.clip.shape = ClipShape::None;
      req.camera = defaultCamera(req.clip, v == "orthographic" ? Projection::Orthographic : Projection::Perspective);
      if (v == "eye inside")
        req.camera.eye = req.clip.center + 0.9 * req.clip.radius * glm::normalize(req.camera.eye - req.clip.center);
      if (v == "tiles") {
        req.tileSize = 8;
        req.camera.eye = req.clip.center + 1.6 * (req.camera.eye - req.clip.center);
        const RenderResult tiled = gpu.render(req);
        EXPECT_EQ(tiled.stats.tileSize, 8);
        EXPECT_GT(tiled.stats.emptyTiles, 0.0) << scene.name;
      }
      const Agreement a = compare(gpu, cpu, req, scene.clip.radius, scene.name + " " + v);
      std::printf("%-14s %-13s %6d %6d %8.3f%% %9.3f%% %11.2e\n", scene.name.c_str(), view, a.gpuHits, a.cpuHits,
                  100 * a.hitMiss(), 100 * a.positions(), a.maxErr);
      EXPECT_GT(a.cpuHits, 100) << scene.name << " " << v;
      EXPECT_GE(a.hitMiss(), kMinHitAgreement) << scene.name << " " << v;
      EXPECT_EQ(a.close, a.both) << scene.name << " " << v << " (max " << a.maxErr << " R)";
      ++cases;
    }
  }
  EXPECT_EQ(cases, 12);
}

// Auto's precision per frame (CertifiedFramePlan::beginFrame): where fp64 is as fast as
// float (llvmpipe), a scene's first frame is certified in double and the next in float, which
// stays where float redoes at most 10% of the rays, on the CPU or on the halves of their band
// windows (Barth's sextic), and gives way to double where it redoes more (Endraß's octic, ~25%
// on the halves of its first float frame, searches the halves alone instead, below); a new
// formula starts in double again. From degree 26 every frame is float (kFloatFromDegree). Every
// frame, in either precision, agrees with the CPU renderer as the gallery test asks. Elsewhere
// (no fp64, or a GPU's slow fp64) every frame is float.
TEST(GpuAgreement, AutoCertifiesInFloatWhereFloatDecidesTheRays) {
  const auto context = platform::createHeadlessContext();
  GpuRenderer gpu;
  CpuRenderer cpu;
  const auto framesOf = [&](const Scene& scene) {
    std::string precisions;
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    for (int f = 0; f < 3; ++f) {
      RenderRequest req = test::galleryRequest(scene, tape, bound.degree, 128);
      req.camera = turnedAboutUp(req.camera, 0.02 * f);
      req.frameOfSequence = true;
      const Agreement a = compare(gpu, cpu, req, scene.clip.radius, scene.name);
      // d: certified in double; f: in float, the band window whole first; h: in float, its halves
      // alone (CertifiedFramePlan::beginFrame).
      precisions += gpu.usesDouble(bound.degree) ? 'd' : gpu.halvesFirst(bound.degree) ? 'h' : 'f';
      EXPECT_GE(a.hitMiss(), kMinHitAgreement) << scene.name << " frame " << f;
      EXPECT_GE(a.positions(), kMinPositionAgreement) << scene.name << " frame " << f;
    }
    return precisions;
  };
  const auto frames = [&](const std::string& name) {
    for (const Scene& scene : test::loadGallery())
      if (scene.name == name) return framesOf(scene);
    ADD_FAILURE() << name << " is not in the gallery";
    return std::string();
  };
  const std::string barth = frames("barth-sextic"), endrass = frames("endrass-octic");
  const std::string compact = framesOf(compactTestScene(32)), again = frames("barth-sextic");
  std::printf("frames in double (d), float (f) or float on the halves (h): barth %s, endrass %s, compact 32 %s, barth "
              "again %s\n",
              barth.c_str(), endrass.c_str(), compact.c_str(), again.c_str());
  // Endraß's octic leaves more than 2% of its rays to the halves on the whole window: its later
  // frames search the halves alone, in float (before, double took over); Barth's keeps the whole
  // first. The compact formula at degree 32 (from degree 13 the halves alone, always) is float
  // from its first frame (CertifiedFramePlan::kFloatFromDegree): 0.01% of its rays to the CPU (a
  // bound per coefficient, the halves from G in double-double), where double's one bound for all
  // left ~57% of a first frame to it.
  if (barth[0] == 'd') { // fp64 as fast as float
    EXPECT_EQ(barth, "dff");
    EXPECT_EQ(endrass, "dfh");
    EXPECT_EQ(compact, "hhh");
    EXPECT_EQ(again, "dff");
  } else {
    EXPECT_EQ(barth + endrass + compact + again, "ffffhhhhhfff");
  }
  // A one-shot render at degree 32, with fp64 or without: certified in float, which leaves the
  // CPU at most 1% of the rays (0.01% measured at 128²; double left 57%).
  {
    const Scene scene = compactTestScene(32);
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    const RenderRequest req = test::galleryRequest(scene, tape, bound.degree, 128);
    const RenderResult r = gpu.render(req);
    EXPECT_FALSE(gpu.usesDouble(bound.degree));
    EXPECT_LE(static_cast<double>(r.stats.repaired), 0.01 * 128 * 128) << r.stats.repaired << " rays to the CPU";
  }
  // A one-shot render searches the whole window first whatever came before it.
  for (const Scene& scene : test::loadGallery())
    if (scene.name == "endrass-octic") {
      const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
      const expr::Tape tape(bound.folded);
      RenderRequest req = test::galleryRequest(scene, tape, bound.degree, 128);
      req.frameOfSequence = true;
      (void)gpu.render(req);
      (void)gpu.render(req); // the halves alone from here
      req.frameOfSequence = false;
      (void)gpu.render(req);
      EXPECT_FALSE(gpu.halvesFirst(bound.degree));
    }
}

} // namespace
} // namespace sc
