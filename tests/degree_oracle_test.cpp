// Every degree from 1 to 40, both renderers against the certified oracle (support/exact_oracle.h:
// exact rational rays, real roots isolated on exact integers). Surfaces: a plane, the unit sphere, the
// compact formula x^d + y^d + z^d + xyz - 1 (d = 3..40, clip sphere 1.5, the default camera),
// and Chmutov's T_d(x) + T_d(y) + T_d(z) + 1 for d = 12..40 in steps of 4 (clip sphere 1.3, eye
// (1.54, 1.12, 3.49), fov 40°: "Exact pictures without doubles"). Criterion on every case: no
// unambiguous pixel wrong (hit/miss differs, or the hit is more than 1e-3 of
// the clip radius from the oracle's). The GPU renderer draws every degree (llvmpipe too, since
// lib/bernstein.glsl keeps its loops within NIR's unroll limit: tests/loop_unroll_test.cpp). ctest runs
// it as is and with fp64 hidden (MESA_EXTENSION_OVERRIDE), so both the float and the double
// certified programs are covered.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/frustum.h"
#include "core/scene.h"
#include "render/cpu/cpu_renderer.h"
#include "support/chebyshev.h"
#include "support/exact_oracle.h"
#include "support/oracle_pixels.h"
#ifdef SURFCAST_TEST_GPU // a build with GL (tests/CMakeLists.txt); the CPU renderer alone otherwise
#include "gl/gl_api.h"
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"
#endif

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace sc {
namespace {

constexpr int kSize = 32;                   // 1024 rays
constexpr double kPositionTolerance = 1e-3; // of the clip radius
// GPU normals against the CPU's: float normals (no fp64) reach 1.5e-2 rad on the gallery
// (tests/normal_test.cpp), so 0.05 rad; at most 1% of the pixels both hit, a near-singular
// point (∇f ~ 0) may turn its normal by any angle in either renderer.
constexpr double kNormalAngle = 0.05;
constexpr double kMaxTurned = 0.01;

struct Case {
  std::string name, formula;
  Camera camera;
  ClipVolume clip;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  ClipVolume compactClip;
  compactClip.radius = 1.5;
  const Camera compactCamera = defaultCamera(compactClip);
  out.push_back({"plane", "x+0.3*y-0.2*z-0.1", compactCamera, compactClip});
  out.push_back({"sphere", "x^2+y^2+z^2-1", compactCamera, compactClip});
  for (int d = 3; d <= 40; ++d)
    out.push_back({"compact-" + std::to_string(d), compactTestFormula(d), compactCamera, compactClip});
  ClipVolume chClip;
  chClip.radius = 1.3;
  Camera chCamera;
  chCamera.eye = {1.54, 1.12, 3.49};
  chCamera.fovYDegrees = 40.0;
  // T_40 included: the frustum form's rays are wrong by ~1e5 there (its samples reach 5e26 at
  // the frustum's corners); the CPU renderer finds that in its measured stage error and traces
  // those rays from the formula (core/ray_polynomial.h).
  for (int d = 12; d <= 40; d += 4) out.push_back({"chmutov-" + std::to_string(d), test::chmutov(d), chCamera, chClip});
  return out;
}

struct Score {
  int unambiguous = 0, wrong = 0, hits = 0;
  double fraction() const { return unambiguous ? static_cast<double>(wrong) / unambiguous : 0.0; }
};

Score score(const SurfaceBuffers& s, const std::vector<test::ExactHit>& truth, const FrustumMap& map, double radius) {
  Score sc;
  test::forEachUnambiguous(s, truth, map, kSize, kSize, [&](const test::OraclePixel& px) {
    ++sc.unambiguous;
    sc.hits += px.truth;
    if (px.hit != px.truth) ++sc.wrong;
    else if (px.hit) sc.wrong += glm::length(px.got - px.exact) / radius > kPositionTolerance;
  });
  return sc;
}

#ifdef SURFCAST_TEST_GPU
// The share of the pixels both renderers hit whose normals differ by more than kNormalAngle.
double normalsTurned(const SurfaceBuffers& a, const SurfaceBuffers& b) {
  int both = 0, turned = 0;
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    if (std::isnan(a.depth[i]) || std::isnan(b.depth[i])) continue;
    ++both;
    const glm::dvec3 na(a.normal[3 * i], a.normal[3 * i + 1], a.normal[3 * i + 2]);
    const glm::dvec3 nb(b.normal[3 * i], b.normal[3 * i + 1], b.normal[3 * i + 2]);
    turned += glm::dot(na, nb) < std::cos(kNormalAngle);
  }
  return both ? static_cast<double>(turned) / both : 0.0;
}
#endif

// The oracle itself at degree 40: Wilkinson-like products of (64 w - i), whose monomial form
// double cannot even evaluate near its roots, with a cluster 2^-40 apart and a double root.
TEST(ExactOracle, FindsTheFirstRootOfDegree40Products) {
  std::vector<std::pair<long, long>> roots;
  for (long i = 1; i <= 40; ++i) roots.push_back({i, 64}); // i / 64
  test::ExactHit h = test::ExactOracle::firstRootOfProduct(roots, 0.1, 1.0);
  EXPECT_FALSE(h.ambiguous);
  EXPECT_TRUE(h.hit);
  EXPECT_NEAR(h.w, 7.0 / 64.0, 1e-12);
  // 8 roots at 0.5 + k 2^-30 (k = 0..7), three more: the first in [0.3, 1] is exactly 0.5.
  roots.clear();
  for (long k = 0; k < 8; ++k) roots.push_back({(1l << 29) + k, 1l << 30});
  roots.push_back({1, 10});
  roots.push_back({2, 10});
  roots.push_back({9, 10});
  h = test::ExactOracle::firstRootOfProduct(roots, 0.3, 1.0);
  EXPECT_TRUE(h.hit && !h.ambiguous);
  EXPECT_NEAR(h.w, 0.5, 1e-12);
  // A double root first: a touching ray, ambiguous.
  roots.push_back({3, 10});
  roots.push_back({3, 10});
  h = test::ExactOracle::firstRootOfProduct(roots, 0.25, 1.0);
  EXPECT_TRUE(h.ambiguous);
  EXPECT_NEAR(h.w, 0.3, 1e-12);
  // None in the interval.
  h = test::ExactOracle::firstRootOfProduct({{1, 3}, {2, 3}}, 0.4, 0.6);
  EXPECT_FALSE(h.hit || h.ambiguous);
}

TEST(DegreeOracle, EveryDegreeOneToFortyBothRenderers) {
#ifdef SURFCAST_TEST_GPU
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GpuRenderer gpu;
  std::printf("GL: %s; GPU certified in %s\n", platform::rendererString().c_str(),
              gpu.usesDouble(12) ? "double" : "float");
  ASSERT_EQ(gpu.maxDegree(), 40) << "the GPU renderer must draw every degree to 40";
#else
  std::printf("a build without GL: the CPU renderer only\n");
#endif
  CpuRenderer cpu;
  std::printf("%-12s %3s %6s %5s %9s %9s %9s %9s\n", "case", "deg", "clear", "hits", "cpu wrong", "gpu wrong",
              "gpu rep.", "normals");
  for (const Case& c : cases()) {
    const expr::BoundFormula bound = expr::compileFormula(c.formula, {});
    const expr::Tape tape(bound.folded);
    RenderRequest req;
    req.formula = &tape;
    req.degree = bound.degree;
    req.camera = c.camera;
    req.clip = c.clip;
    req.width = req.height = kSize;
    req.surfaceBuffers = true;
    const FrustumMap map(req.camera, req.clip, 1.0);
    const test::ExactOracle oracle(bound.folded, map, kSize, kSize);
    const std::vector<test::ExactHit> truth = oracle.traceImage();
    const RenderResult cpuResult = cpu.render(req);
    const Score onCpu = score(cpuResult.surface, truth, map, c.clip.radius);
    EXPECT_EQ(onCpu.wrong, 0) << c.name << ": CPU renderer";
    std::printf("%-12s %3d %6d %5d %8.3f%%", c.name.c_str(), bound.degree, onCpu.unambiguous, onCpu.hits,
                100.0 * onCpu.fraction());
#ifndef SURFCAST_TEST_GPU
    std::printf("\n");
#else
    const RenderResult g = gpu.render(req);
    const Score onGpu = score(g.surface, truth, map, c.clip.radius);
    EXPECT_EQ(onGpu.wrong, 0) << c.name << ": GPU renderer";
    const double turned = normalsTurned(g.surface, cpuResult.surface);
    EXPECT_LE(turned, kMaxTurned) << c.name << ": GPU normals against the CPU's";
    std::printf(" %8.3f%% %8.3f%% %8.3f%%\n", 100.0 * onGpu.fraction(), 100.0 * g.stats.repairedFraction(),
                100.0 * turned);
#endif
    std::fflush(stdout);
  }
}

} // namespace
} // namespace sc
