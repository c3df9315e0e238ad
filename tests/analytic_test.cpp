// Analytic image tests: pictures whose every pixel is known in closed form, for both renderers.
// Orthographic camera at (0, 0, 5) looking down -z with view height 4, so pixel (p, q) of a
// W x H image looks along the ray through (x, y) = (4 (p+0.5)/W - 2, 2 - 4 (q+0.5)/H).
//   unit sphere: hit iff x^2 + y^2 < 1, depth 5 - sqrt(1 - x^2 - y^2);
//   plane z = 0.3 in a box: hit everywhere inside the box, depth 4.7;
//   torus (R = 1, r = 0.4) seen along its axis: hit iff 0.6 < sqrt(x^2 + y^2) < 1.4.
// Pixels whose center lies within half a pixel of a silhouette may go either way.
// The normal AOV against the closed forms too (facing the viewer, +z): the sphere's (x, y, z),
// the plane's (0, 0, 1), the torus's (p - c) / r with c the nearest point of its core circle.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "platform/context.h"
#include "render/cpu/cpu_renderer.h"
#include "render/gpu/gpu_renderer.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <functional>

namespace sc {
namespace {

constexpr int kSize = 128;

struct Expected {
  std::function<double(double, double)> signedDistance; // < 0 inside the silhouette (in world units)
  std::function<double(double, double)> depth;
  std::function<glm::dvec3(double, double)> normal; // unit, at the hit seen through (x, y)
};

struct Tolerances {
  double depth;
  double normal; // radians
};

RenderRequest orthoRequest(const expr::Tape& tape, int degree, ClipVolume clip) {
  RenderRequest req;
  req.formula = &tape;
  req.degree = degree;
  req.clip = clip;
  req.camera.projection = Projection::Orthographic;
  req.camera.eye = {0, 0, 5};
  req.camera.orthoHeight = 4.0;
  req.width = req.height = kSize;
  req.surfaceBuffers = true;
  return req;
}

void check(const char* what, const RenderResult& r, const Expected& e, const Tolerances& tol) {
  const double pixel = 4.0 / kSize;
  int wrong = 0, hits = 0;
  double worstDepth = 0, worstNormal = 0;
  for (int q = 0; q < kSize; ++q)
    for (int p = 0; p < kSize; ++p) {
      const double x = 4.0 * (p + 0.5) / kSize - 2.0, y = 2.0 - 4.0 * (q + 0.5) / kSize;
      const double sd = e.signedDistance(x, y);
      const bool hit = r.surface.hit(p, q);
      hits += hit;
      if (std::fabs(sd) < 0.5 * pixel) continue; // on the silhouette: either is right
      if (hit != (sd < 0)) {
        ++wrong;
        continue;
      }
      if (!hit) continue;
      const std::size_t i = static_cast<std::size_t>(q) * kSize + p;
      worstDepth = std::max(worstDepth, std::fabs(r.surface.depth[i] - e.depth(x, y)));
      const glm::dvec3 n(r.surface.normal[3 * i], r.surface.normal[3 * i + 1], r.surface.normal[3 * i + 2]);
      worstNormal = std::max(worstNormal, std::acos(std::clamp(glm::dot(n, e.normal(x, y)), -1.0, 1.0)));
    }
  std::printf("%-28s hits %5d, wrong coverage %d, worst depth error %.2e, worst normal %.2e rad\n", what, hits, wrong,
              worstDepth, worstNormal);
  EXPECT_EQ(wrong, 0) << what;
  EXPECT_LE(worstDepth, tol.depth) << what;
  EXPECT_LE(worstNormal, tol.normal) << what;
  EXPECT_GT(hits, 0) << what;
}

void runAll(const std::function<RenderResult(const RenderRequest&)>& render, const char* name, const Tolerances& tol) {
  ClipVolume sphere;
  sphere.radius = 2.0;
  const expr::BoundFormula s = expr::compileFormula("x^2+y^2+z^2-1", {});
  const expr::Tape sTape(s.folded);
  check((std::string(name) + " unit sphere").c_str(), render(orthoRequest(sTape, 2, sphere)),
        {[](double x, double y) { return std::hypot(x, y) - 1.0; },
         [](double x, double y) { return 5.0 - std::sqrt(std::max(0.0, 1.0 - x * x - y * y)); },
         [](double x, double y) { return glm::dvec3(x, y, std::sqrt(std::max(0.0, 1.0 - x * x - y * y))); }},
        tol);

  ClipVolume box;
  box.shape = ClipShape::Box;
  box.halfExtent = {1.5, 1.0, 1.0};
  const expr::BoundFormula pl = expr::compileFormula("z-0.3", {});
  const expr::Tape pTape(pl.folded);
  check((std::string(name) + " plane in a box").c_str(), render(orthoRequest(pTape, 1, box)),
        {[](double x, double y) { return std::max(std::fabs(x) - 1.5, std::fabs(y) - 1.0); },
         [](double, double) { return 4.7; }, [](double, double) { return glm::dvec3(0.0, 0.0, 1.0); }},
        tol);

  const expr::BoundFormula t =
      expr::compileFormula("(x^2+y^2+z^2+R^2-r^2)^2-4*R^2*(x^2+y^2)", {{"R", 1.0}, {"r", 0.4}});
  const expr::Tape tTape(t.folded);
  check((std::string(name) + " torus silhouette").c_str(), render(orthoRequest(tTape, 4, sphere)),
        {[](double x, double y) { return std::fabs(std::hypot(x, y) - 1.0) - 0.4; },
         [](double x, double y) {
           const double rho = std::hypot(x, y) - 1.0;
           return 5.0 - std::sqrt(std::max(0.0, 0.16 - rho * rho));
         },
         [](double x, double y) {
           const double rho = std::hypot(x, y);
           const glm::dvec3 core(x / rho, y / rho, 0.0); // R = 1
           const glm::dvec3 hit(x, y, std::sqrt(std::max(0.0, 0.16 - (rho - 1.0) * (rho - 1.0))));
           return (hit - core) / 0.4;
         }},
        tol);
}

TEST(Analytic, CpuRendererMatchesClosedForms) {
  CpuRenderer cpu;
  runAll([&](const RenderRequest& r) { return cpu.render(r); }, "cpu", {1e-9, 1e-6});
}

TEST(Analytic, GpuRendererMatchesClosedForms) {
  const auto context = platform::createHeadlessContext();
  GpuRenderer gpu;
  // Float shaders: depth to ~1e-6 of the 5-unit depth range, and the tangent grazing band;
  // normals as tests/normal_test.cpp allows: the normal AOV is stored in float (measured here:
  // 4.4e-4 rad in double, 4.9e-4 in float, both on the torus next to its silhouette).
  runAll([&](const RenderRequest& r) { return gpu.render(r); }, "gpu", {2e-4, gpu.usesDouble(4) ? 2e-3 : 5e-2});
}

} // namespace
} // namespace sc
