// Normals, checked apart from the images: the normal AOV of both renderers against ∇f at the
// rendered hit, on the whole gallery (∇f by central differences of the tape evaluator, which
// shares nothing with the renderers' Bernstein-form gradients), and in closed form for the
// sphere and the torus (tests/analytic_test.cpp). The AOV is the unit normal facing the viewer,
// so ∇f is normalized and turned toward the eye before the comparison.
//
// Where the comparison is made: at hits whose |∇f| is at least kConditioned of the image's
// median |∇f|. Near singular points (∇f -> 0, exactly what record surfaces show) the normal is
// ill-conditioned: the rendered hit lies within the root finder's width of the true surface and
// a normal there may turn by anything, in every renderer; that is a property of the pixel, not
// an exemption of a surface, and every surface is checked.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/scene.h"
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"
#include "render/gpu/passes.h"
#include "support/gallery.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <vector>

namespace sc {
namespace {

constexpr int kSize = 64;
constexpr double kConditioned = 1e-2;
// At least this share of the hits is compared (measured: 85% on vielesing-nonic, 87% on
// sarti-dodecic, 100% on surfaces without singular points), so the filter cannot hide a wrong
// gradient everywhere.
constexpr double kMinCompared = 0.8;
// Angles between the AOV normal and ∇f, in radians, measured at 64x64 on the gallery, worst
// surface in brackets, with the margin kept:
//   CPU renderer (double, exact ∇g of the frustum form): 2.7e-6 (endrass-octic-real) -> 1e-5;
//   GPU in double (fp64, llvmpipe): 3.7e-4 -> 2e-3;
//   GPU in float (fp64 hidden): 1.5e-2 (barth-morphing; shade.frag's gradient contraction in
//   float loses ~2^-24 times the coefficients' condition) -> 5e-2.
// The central differences themselves (h = 1e-5 R) are good to ~1e-9 here.
constexpr double kCpuTolerance = 1e-5;
constexpr double kGpuDoubleTolerance = 2e-3;
constexpr double kGpuFloatTolerance = 5e-2;

struct NormalScore {
  int hits = 0;
  int compared = 0;
  int wrong = 0;
  double worst = 0.0; // radians
};

glm::dvec3 gradientByDifferences(const expr::Tape& tape, const glm::dvec3& p, double h) {
  glm::dvec3 g;
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 e(0.0);
    e[a] = h;
    const glm::dvec3 lo = p - e, hi = p + e;
    g[a] = (tape.evaluate(hi.x, hi.y, hi.z) - tape.evaluate(lo.x, lo.y, lo.z)) / (2.0 * h);
  }
  return g;
}

NormalScore scoreNormals(const RenderResult& r, const expr::Tape& tape, const RenderRequest& req, double tolerance) {
  const FrustumMap map(req.camera, req.clip, 1.0);
  const double h = 1e-5 * req.clip.boundingRadius();
  std::vector<glm::dvec3> grads(static_cast<std::size_t>(kSize) * kSize, glm::dvec3(0.0));
  std::vector<double> lengths;
  for (std::size_t i = 0; i < grads.size(); ++i) {
    if (std::isnan(r.surface.depth[i])) continue;
    const glm::dvec3 p(r.surface.position[3 * i], r.surface.position[3 * i + 1], r.surface.position[3 * i + 2]);
    grads[i] = gradientByDifferences(tape, p, h);
    lengths.push_back(glm::length(grads[i]));
  }
  NormalScore s;
  s.hits = static_cast<int>(lengths.size());
  if (lengths.empty()) return s;
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(lengths.size() / 2), lengths.end());
  const double floor = kConditioned * lengths[lengths.size() / 2]; // of the median |∇f|
  for (std::size_t i = 0; i < grads.size(); ++i) {
    if (std::isnan(r.surface.depth[i]) || !(glm::length(grads[i]) >= floor)) continue;
    const glm::dvec3 p(r.surface.position[3 * i], r.surface.position[3 * i + 1], r.surface.position[3 * i + 2]);
    const glm::dvec3 toEye = map.perspective() ? glm::normalize(map.eye() - p) : -map.forward();
    glm::dvec3 want = glm::normalize(grads[i]);
    if (glm::dot(want, toEye) < 0.0) want = -want;
    const glm::dvec3 got(r.surface.normal[3 * i], r.surface.normal[3 * i + 1], r.surface.normal[3 * i + 2]);
    const double angle = std::acos(std::clamp(glm::dot(want, got) / std::max(glm::length(got), 1e-300), -1.0, 1.0));
    ++s.compared;
    s.wrong += !(angle <= tolerance);
    s.worst = std::max(s.worst, angle);
  }
  return s;
}

TEST(Normals, BothRenderersMatchTheGradientOnTheGallery) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GpuRenderer gpu;
  CpuRenderer cpu;
  int surfaces = 0;
  for (const Scene& scene : test::loadGallery()) {
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    const RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
    const NormalScore c = scoreNormals(cpu.render(req), tape, req, kCpuTolerance);
    const double gpuTolerance = gpu.usesDouble(bound.degree) ? kGpuDoubleTolerance : kGpuFloatTolerance;
    const NormalScore g = scoreNormals(gpu.render(req), tape, req, gpuTolerance);
    for (const auto& [name, score, tolerance] :
         {std::tuple{"CPU", c, kCpuTolerance}, std::tuple{"GPU", g, gpuTolerance}}) {
      EXPECT_EQ(score.wrong, 0) << scene.name << ", " << name << ": " << score.wrong << " normals off by more than "
                                << tolerance << " rad (worst " << score.worst << ")";
      EXPECT_GE(score.compared, kMinCompared * score.hits) << scene.name << ", " << name;
      EXPECT_GT(score.hits, 0) << scene.name << ", " << name;
    }
    std::printf("%-26s cpu %5d/%5d compared, worst %.2e rad | gpu %5d/%5d, worst %.2e rad\n", scene.name.c_str(),
                c.compared, c.hits, c.worst, g.compared, g.hits, g.worst);
    ++surfaces;
  }
  EXPECT_EQ(surfaces, 55); // the first surface of each scene
}

// High degrees: the compact formula x^d + y^d + z^d + xyz - 1 (clip sphere 1.5, the default
// camera). In float (fp64 hidden: Normals.GalleryWithoutFp64) from gpu::kFormulaNormalsFrom the
// GPU's normals come from the formula on the CPU, at its certain root (kFormulaTolerance); below
// it float's own, within kGpuFloatTolerance. Measured worst angles of float's own
// normals here (64²), with kFormulaNormalsFrom above 40: degree 20 9.9e-5 rad, 24 7.0e-4, 28
// 6.0e-3, 32 2.6e-2, 36 0.14 and 40 0.97 (this test then fails at 36 and 40); at 40 5.6% of a 256²
// image's pixels were off by up to 52/255.
// The formula's normals: measured 1.1e-5 rad at degrees 28-40 (the GPU in double 1.5e-5 at 40),
// the central differences' own error there (h^2 |f'''| / 6 against |grad f| for x^40, h = 1e-5 R)
// with the normals and positions in float; a tenfold margin.
constexpr double kFormulaTolerance = 1e-4;

TEST(Normals, HighDegreesMatchTheGradient) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GpuRenderer gpu;
  for (const int d : {20, 24, 28, 32, 36, 40}) {
    const Scene scene = compactTestScene(d);
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, {});
    const expr::Tape tape(bound.folded);
    const RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
    const RenderResult r = gpu.render(req);
    const bool fromFormula = !gpu.usesDouble(d) && d >= gpu::kFormulaNormalsFrom;
    const double tolerance =
        fromFormula ? kFormulaTolerance : gpu.usesDouble(d) ? kGpuDoubleTolerance : kGpuFloatTolerance;
    const NormalScore g = scoreNormals(r, tape, req, tolerance);
    std::printf("degree %2d: gpu %5d/%5d compared, worst %.2e rad (tolerance %.0e), %lld normals from the formula\n", d,
                g.compared, g.hits, g.worst, tolerance, r.stats.formulaNormals);
    EXPECT_EQ(g.wrong, 0) << "degree " << d << ": worst " << g.worst;
    EXPECT_GE(g.compared, kMinCompared * g.hits) << "degree " << d;
    EXPECT_GT(g.hits, 0) << "degree " << d;
    if (fromFormula) {
      // Every hit's normal from the formula, or from the CPU's trace of a ray float left to it.
      EXPECT_GE(r.stats.formulaNormals + r.stats.repaired, g.hits) << "degree " << d;
    }
  }
}

} // namespace
} // namespace sc
