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
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"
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

} // namespace
} // namespace sc
