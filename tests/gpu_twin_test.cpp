// The GLSL root finder and Bernstein evaluation (shaders/lib/root_finder.glsl, bernstein.glsl)
// against their C++ twins (core/root_finder.h, core/bernstein.h), value by value, on the hard
// cases of root_finder_test.cpp: simple, double, quadruple and clustered roots, no root, a root
// at the interval's end, a sub-interval, a coefficient spread of 1e12 at degree 40, and random
// roots at every degree. The rows go to probe.frag (the pass table's Probe) in a buffer
// texture; one fragment per row runs the same functions the root pass runs, in float and, where
// the GL has fp64, in double, with the root pass's settings (tolerance 1e-6, 64 subdivision
// steps, exact zero). The C++ twin runs on the same values in the same precision.
#include "core/root_finder.h"
#include "gl/gl_api.h"
#include "gl/objects.h"
#include "platform/context.h"
#include "render/gpu/gpu_detail.h"
#include "render/gpu/passes.h"
#include "support/bernstein_cases.h"
#include "support/probe_pass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

namespace sc {
namespace {

constexpr float kTolerance = gpu::kRootTolerance; // the root pass's settings
constexpr int kMaxSteps = gpu::kRootMaxSteps;

struct Row {
  std::vector<double> c;
  double a = 0, b = 1, t = 0.37;
};

// The hard cases, grouped by degree (one program per degree, as the renderer has).
std::map<int, std::vector<Row>> hardCases() {
  std::map<int, std::vector<Row>> rows;
  const auto add = [&](std::vector<double> c, double a = 0.0, double b = 1.0, double t = 0.37) {
    const int d = static_cast<int>(c.size()) - 1;
    rows[d].push_back({std::move(c), a, b, t});
  };
  add(test::fromRoots({0.7, 0.3, 0.9}));
  add(test::fromRoots({1.5, -0.5, 2.0}));
  add({1.0, 2.0, 0.5, 3.0});
  add(test::fromRoots({0.4, 0.4, 0.8}), 0.0, 1.0, 0.4);
  std::vector<double> lifted = test::fromRoots({0.4, 0.4});
  for (double& v : lifted) v += 1e-3;
  add(lifted);
  add(test::fromRoots({0.55, 0.55, 0.55, 0.55, 0.1 - 1.0}), 0.0, 1.0, 0.55);
  add(test::fromRoots({0.5001, 0.5, 0.5002, 0.9, 0.2 + 1.0}));
  add(test::fromRoots({0.2, 0.6}), 0.3, 1.0);
  add(test::fromRoots({0.2, 0.6}), 0.65, 1.0);
  add(test::fromRoots({0.0, 0.5}), 0.0, 1.0, 0.0);
  std::vector<double> spread{0.123456};
  for (int i = 0; i < 39; ++i) spread.push_back(1.2 + 0.05 * i);
  add(test::fromRoots(spread, 1e12), 0.0, 1.0, 0.9);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int d = 1; d <= 20; ++d)
    for (int trial = 0; trial < 24; ++trial) {
      std::vector<double> roots(static_cast<std::size_t>(d));
      for (double& r : roots) r = u(rng);
      add(test::fromRoots(roots), 0.0, 1.0, trial / 23.0); // t across [0, 1], ends included
    }
  return rows;
}

struct GpuAnswer {
  float w, changes;
  double value, derivative;
};

// Runs probe.frag on the rows of one degree; returns one answer per row.
std::vector<GpuAnswer> runProbe(int d, const std::vector<Row>& rows, bool inDouble) {
  const int pack = inDouble ? 2 : 4, n = d + 1;
  std::vector<std::vector<double>> values;
  for (const Row& row : rows) {
    values.push_back(row.c);
    values.back().insert(values.back().end(), {row.a, row.b, row.t});
  }
  gpu::ProgramConfig config;
  config.degree = d;
  config.texelsPerRow = (n + pack - 1) / pack;
  config.coefficients = config.texelsPerRow * pack;
  config.inDouble = inDouble;
  gl::Program program = gpu::buildPass(gpu::Pass::Probe, config);
  const int width = static_cast<int>(rows.size());
  const std::vector<std::vector<float>> targets = test::drawRows(
      program, test::packRows(values, static_cast<std::size_t>(d) + 4, inDouble), inDouble, width, 2,
      [](gl::Program& p) {
        gl::gl.Uniform1f(p.uniform("uTolerance"), kTolerance);
        gl::gl.Uniform1i(p.uniform("uMaxSteps"), kMaxSteps);
      });
  const std::vector<float>&a = targets[0], &v = targets[1];
  std::vector<GpuAnswer> out;
  for (int i = 0; i < width; ++i) {
    const std::size_t k = 4 * static_cast<std::size_t>(i);
    out.push_back({a[k], a[k + 1], static_cast<double>(v[k]) + v[k + 1], static_cast<double>(v[k + 2]) + v[k + 3]});
  }
  return out;
}

// The C++ twin in Real on the same values, against the GPU's answers. Roots: the same root
// within twice the tolerance (each side stops within it), or none on both sides. B and B':
// within 16 units of Real's rounding of the condition sums Σ |c_i| B_i(t) and d Σ |Δc_i| B_i(t)
// (the O(d) evaluation's error bound, with float's or double's unit on both sides).
template <class Real>
int compareRows(int d, const std::vector<Row>& rows, const std::vector<GpuAnswer>& gpu, const char* what) {
  int mismatches = 0;
  const double unit = std::numeric_limits<Real>::epsilon();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<Real> c(rows[r].c.begin(), rows[r].c.end()), absC(c.size()), absDiff(c.size() > 1 ? c.size() - 1 : 1);
    for (std::size_t i = 0; i < c.size(); ++i) absC[i] = std::fabs(c[i]);
    for (std::size_t i = 0; i + 1 < c.size(); ++i) absDiff[i] = std::fabs(c[i + 1] - c[i]);
    RootFinderOptions<Real> opt;
    opt.tolerance = static_cast<Real>(kTolerance);
    opt.zeroRelative = 0;
    opt.maxSteps = kMaxSteps;
    const Real a = static_cast<Real>(rows[r].a), b = static_cast<Real>(rows[r].b), t = static_cast<Real>(rows[r].t);
    const RootResult<Real> cpu = firstRoot(c.data(), d, a, b, opt);
    const bool gpuFound = gpu[r].w >= 0.0f;
    bool ok =
        cpu.found == gpuFound && (!gpuFound || std::fabs(static_cast<double>(cpu.w) - gpu[r].w) <= 2.0 * kTolerance);
    ok = ok && static_cast<int>(gpu[r].changes) == detail::signChanges(c.data(), d, Real(0));
    const double value = static_cast<double>(evaluateBernstein(c.data(), d, t));
    const double valueBound = 16 * unit * static_cast<double>(evaluateBernsteinDeCasteljau(absC.data(), d, t));
    ok = ok && std::fabs(value - gpu[r].value) <= valueBound;
    if (d > 0) {
      const double derivative = static_cast<double>(evaluateBernsteinDerivative(c.data(), d, t));
      const double derivativeBound =
          16 * unit * d * static_cast<double>(evaluateBernsteinDeCasteljau(absDiff.data(), d - 1, t));
      ok = ok && std::fabs(derivative - gpu[r].derivative) <= derivativeBound;
    }
    if (!ok) {
      ++mismatches;
      ADD_FAILURE() << what << " degree " << d << " row " << r << ": C++ root "
                    << (cpu.found ? static_cast<double>(cpu.w) : -1.0) << ", GLSL " << gpu[r].w << "; B(t) " << value
                    << " vs " << gpu[r].value;
    }
  }
  return mismatches;
}

TEST(GpuTwins, GlslRootFinderMatchesItsCppTwinValueByValue) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  const std::map<int, std::vector<Row>> cases = hardCases();
  int rows = 0, degrees = 0;
  for (const auto& [d, list] : cases) {
    EXPECT_EQ(compareRows<float>(d, list, runProbe(d, list, false), "float"), 0);
    if (major >= 4) {
      EXPECT_EQ(compareRows<double>(d, list, runProbe(d, list, true), "double"), 0);
    }
    rows += static_cast<int>(list.size());
    ++degrees;
  }
  std::printf("%d rows at %d degrees compared, in float%s\n", rows, degrees, major >= 4 ? " and double" : "");
  EXPECT_GE(degrees, 21); // 1..20 and 40
}

} // namespace
} // namespace sc
