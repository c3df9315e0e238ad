// The certified GLSL finder (shaders/lib/certified_root.glsl) against the exact roots of what it
// is given, decision by decision, at degrees 1 to 40, in float (with a bound per coefficient to
// degree 37 and one for all above, as the renderer runs it) and, where the GL has fp64, in double.
// Each row, a Bernstein polynomial with exact (float or double) coefficients c_k, an interval
// [a, b] and a start bound e, goes to certified_probe.frag (gpu::Pass::CertifiedProbe), which
// runs certifiedFirstRootWidths as the root pass does. Where it says "certain":
// - no root: the exact polynomial has no zero in [a, b] at all (FLINT, exact integers);
// - a root at w, within `within`: the exact first zero in [a, b] lies within `within` of w (the
//   finder excluded everything before it for certain, and pinned it by certain signs).
// The rows are the hard cases: random roots, clusters, a double root lifted by ε (near-tangent
// rays), roots near the interval's ends, a spread of 1e12, random coefficients, sub-intervals,
// and start bounds of 0 and of the coefficients' own rounding. What it leaves uncertain is
// counted (the renderer redoes those rays), not judged.
#include "gl/gl_api.h"
#include "gl/objects.h"
#include "platform/context.h"
#include "render/certified_frame_plan.h"
#include "render/gpu/gpu_detail.h"
#include "render/gpu/passes.h"
#include "support/bernstein_cases.h"
#include "support/exact_oracle.h"
#include "support/probe_pass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace sc {
namespace {

constexpr float kTolerance = gpu::kRootTolerance; // the root pass's settings
constexpr int kMaxSteps = gpu::kRootMaxSteps;
constexpr float kDelta = 1e-4f; // δ, as the root pass's default view

struct Row {
  std::vector<double> c;
  double a = 0.0, b = 1.0, e = 0.0;
};

// The rows of one degree, their coefficients rounded to the working precision (then exact).
std::vector<Row> casesOfDegree(int d, bool inDouble) {
  std::vector<Row> rows;
  std::mt19937 rng(1000 + d);
  std::uniform_real_distribution<double> root(-0.5, 1.5), unit(-1.0, 1.0);
  const auto add = [&](std::vector<double> c, double a = 0.0, double b = 1.0) {
    double largest = 0.0;
    for (double& v : c) {
      v = inDouble ? v : static_cast<double>(static_cast<float>(v));
      largest = std::max(largest, std::fabs(v));
    }
    const double u = inDouble ? 0x1p-53 : 0x1p-24;
    const double fa = inDouble ? a : static_cast<float>(a), fb = inDouble ? b : static_cast<float>(b);
    rows.push_back({c, fa, fb, 1e-30});          // exact coefficients
    rows.push_back({c, fa, fb, 4.0 * u * largest}); // as if they came rounded
  };
  const auto roots = [&](int count) {
    std::vector<double> r(static_cast<std::size_t>(count));
    for (double& x : r) x = root(rng);
    return r;
  };
  for (int trial = 0; trial < 6; ++trial) {
    add(test::fromRoots(roots(d)));
    add(test::fromRoots(roots(d)), 0.3, 0.8);
  }
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> c(static_cast<std::size_t>(d) + 1);
    for (double& v : c) v = unit(rng);
    add(c);
  }
  if (d >= 2) {
    for (const double eps : {1e-3, 1e-5, 1e-7}) { // (t - 0.4)^2 (rest) + ε: near-tangent
      std::vector<double> r = roots(d - 2);
      for (double& x : r) x = x < 0.5 ? x - 1.0 : x + 1.0; // the rest's roots off [0, 1]
      r.insert(r.begin(), {0.4, 0.4});
      std::vector<double> c = test::fromRoots(r);
      for (double& v : c) v += eps * (c[0] > 0 ? 1.0 : -1.0);
      add(c);
      for (double& v : c) v -= 2.0 * eps * (c[0] > 0 ? 1.0 : -1.0); // two roots 2 sqrt(ε / k) apart
      add(c);
    }
    std::vector<double> cluster; // d roots 1e-3 apart about 0.5
    for (int i = 0; i < d; ++i) cluster.push_back(0.5 + 1e-3 * (i - d / 2));
    add(test::fromRoots(cluster));
    std::vector<double> ends = roots(d);
    ends[0] = 0.001;
    ends[1] = 0.999;
    add(test::fromRoots(ends));
  }
  if (d >= 12) {
    std::vector<double> spread{0.123456};
    for (int i = 1; i < d; ++i) spread.push_back(1.2 + 0.05 * i);
    add(test::fromRoots(spread, 1e12));
  }
  return rows;
}

struct GpuAnswer {
  float w, certain, next, within;
};

std::vector<GpuAnswer> runProbe(int d, const std::vector<Row>& rows, bool inDouble, bool localBounds) {
  const int pack = inDouble ? 2 : 4, n = d + 1;
  std::vector<std::vector<double>> values;
  for (const Row& row : rows) {
    values.push_back(row.c);
    values.back().insert(values.back().end(), {row.a, row.b, row.e});
  }
  gpu::ProgramConfig config;
  config.degree = d;
  config.texelsPerRow = (n + pack - 1) / pack;
  config.coefficients = config.texelsPerRow * pack;
  config.inDouble = inDouble;
  config.certified = true;
  config.localBounds = localBounds;
  gl::Program program = gpu::buildPass(gpu::Pass::CertifiedProbe, config);
  const int width = static_cast<int>(rows.size());
  const std::vector<float> v =
      test::drawRows(program, test::packRows(values, static_cast<std::size_t>(d) + 4, inDouble), inDouble, width, 1,
                     [](gl::Program& p) {
                       gl::gl.Uniform1f(p.uniform("uTolerance"), kTolerance);
                       gl::gl.Uniform1f(p.uniform("uPositionWidth"), kDelta);
                       gl::gl.Uniform1i(p.uniform("uMaxSteps"), kMaxSteps);
                     })
          .front();
  std::vector<GpuAnswer> out;
  for (int i = 0; i < width; ++i) {
    const float* x = v.data() + 4 * static_cast<std::size_t>(i);
    out.push_back({x[0], x[1], x[2], x[3]});
  }
  return out;
}

struct Tally {
  int rows = 0, certain = 0, wrong = 0;
};

// Each certain answer against the exact roots in [a, b]. The returned w is a float: the root is
// within `within` of it, and w itself within a float's rounding of what the finder held.
void judge(int d, const std::vector<Row>& rows, const std::vector<GpuAnswer>& gpu, const char* what, Tally& tally) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    ++tally.rows;
    if (gpu[r].certain != 1.0f) continue;
    ++tally.certain;
    const Row& row = rows[r];
    std::vector<double> inside;
    for (const auto& [t, multiple] : test::ExactOracle::bernsteinRoots(row.c, row.a, row.b))
      if (t >= row.a && t <= row.b) inside.push_back(t);
    bool ok;
    if (gpu[r].w < 0.0f) {
      ok = inside.empty();
    } else {
      const double slack = 4.0 * 0x1p-24 * std::max(1.0, std::fabs(static_cast<double>(gpu[r].w)));
      ok = !inside.empty() && std::fabs(inside.front() - gpu[r].w) <= gpu[r].within + slack;
    }
    if (!ok) {
      ++tally.wrong;
      ADD_FAILURE() << what << " degree " << d << " row " << r << " [" << row.a << ", " << row.b << "] e " << row.e
                    << ": certain " << (gpu[r].w < 0 ? "no root" : "root") << " w " << gpu[r].w << " within "
                    << gpu[r].within << ", exact first root "
                    << (inside.empty() ? -1.0 : inside.front()) << " (" << inside.size() << " in [a, b])";
    }
  }
}

TEST(CertifiedProbe, EveryCertainDecisionOfTheGlslFinderIsExact) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  // Degrees where the programs change: the bound per coefficient's end (37, 38), the loops'
  // splits at 32 steps (31-33), and a spread between.
  const int degrees[] = {1, 2, 3, 4, 5, 6, 8, 10, 12, 13, 16, 20, 24, 28, 31, 32, 33, 36, 37, 38, 40};
  Tally inFloat, inDouble;
  for (const int d : degrees) {
    const bool local = d <= CertifiedFramePlan::kLocalBoundsMaxDegree;
    const std::vector<Row> rows = casesOfDegree(d, false);
    judge(d, rows, runProbe(d, rows, false, local), "float", inFloat);
    if (major >= 4) {
      const std::vector<Row> doubles = casesOfDegree(d, true);
      judge(d, doubles, runProbe(d, doubles, true, false), "double", inDouble);
    }
  }
  std::printf("certified GLSL finder: float %d rows, %d certain, %d wrong; double %d rows, %d certain, %d wrong\n",
              inFloat.rows, inFloat.certain, inFloat.wrong, inDouble.rows, inDouble.certain, inDouble.wrong);
  EXPECT_EQ(inFloat.wrong + inDouble.wrong, 0);
  // The test judges decisions only where there are some: most rows must be decided.
  EXPECT_GT(inFloat.certain, inFloat.rows / 2);
  if (major >= 4) {
    EXPECT_GT(inDouble.certain, inDouble.rows / 2);
  }
}

} // namespace
} // namespace sc
