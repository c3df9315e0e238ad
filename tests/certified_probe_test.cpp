// The certified GLSL finder (shaders/lib/certified_root.glsl) against the exact roots of what it
// is given, decision by decision, at degrees 1 to 40, in float (with a bound per coefficient, as
// the renderer runs it) and, where the GL has fp64, in double (one bound for all).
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
#include "core/certified_root.h"
#include "render/certified_frame_plan.h"
#include "render/gpu/gpu_detail.h"
#include "render/gpu/passes.h"
#include "support/bernstein_cases.h"
#include "support/exact_oracle.h"
#include "support/probe_pass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <utility>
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

// The C++ twin (core/certified_root.h) on a row, with every comparison's bound scaled by m:
// at(k) and evaluation() are the twin's, times m; the updates carry the unscaled bound. m = 1 is
// the finder itself; m != 1 is the finder with every sign test, exclusion and evaluation bound
// m times as large, which is what tells a decision that the twins' arithmetic decides (floats
// rounded up here, doubles there) from one the bounds decide.
template <class Real, class Inner> struct ScaledBound {
  static constexpr bool kIsolatedBySigns = Inner::kIsolatedBySigns;
  Inner inner{};
  double m = 1.0;
  double at(int k) const { return inner.at(k) * m; }
  bool finite() const { return inner.finite(); }
  void split(const Real* c, int d, double t, ScaledBound& left, ScaledBound& right) const {
    inner.split(c, d, t, left.inner, right.inner);
    left.m = right.m = m;
  }
  double evaluation(const Real* c, int d, double t) const { return inner.evaluation(c, d, t) * m; }
};

constexpr int kN = kMaxBernsteinDegree + 1;
constexpr int kMaxDegree = 40; // the GPU renderer's (GpuRenderer::maxDegree)

template <class Real, class Inner> CertifiedRoot twinOf(const Row& row, int d, Inner inner, double m) {
  std::array<Real, kN> c{};
  for (int k = 0; k <= d; ++k) c[static_cast<std::size_t>(k)] = static_cast<Real>(row.c[static_cast<std::size_t>(k)]);
  CertifiedOptions opt;
  opt.tolerance = kTolerance;
  opt.positionWidth = kDelta;
  opt.maxSteps = kMaxSteps;
  return certified::firstRoot<Real, kN>(c.data(), d, row.a, row.b, ScaledBound<Real, Inner>{inner, m}, opt);
}

// The twin as the shader runs: float with a bound per coefficient (LOCAL_BOUNDS), float with
// one bound, or double with one bound; the start bound e rounded to float, as the probe reads it.
CertifiedRoot cppTwin(const Row& row, int d, bool inDouble, bool local, double m) {
  const double e = static_cast<float>(row.e);
  if (inDouble) return twinOf<double>(row, d, certified::UniformBound<double>{e}, m);
  if (!local) return twinOf<float>(row, d, certified::UniformBound<float>{e}, m);
  certified::LocalBound<float, kN> bound;
  for (int k = 0; k <= d; ++k) bound.e[static_cast<std::size_t>(k)] = e;
  return twinOf<float>(row, d, bound, m);
}

// A decision: no root (0), a root (1), uncertain (2).
int decisionOf(bool certain, bool found) { return certain ? (found ? 1 : 0) : 2; }

struct TwinTally {
  int rows = 0, stable = 0, disagree = 0, certainRoots = 0;
  double worstApart = 0.0; // |w_glsl − w_c++| / (within_glsl + within_c++), over certain roots both
  double worstNext = 0.0;  // |next_glsl − next_c++| over the same
};

// How far the ends of the intervals the twins decide a root on may be apart: the GLSL keeps lo
// and hi in float, the C++ in double, and each of up to kMaxSteps splits rounds mid = lo + t
// (hi − lo) once in float; 64 roundings of a w in [0, 1] are within 64 2^-24 ~ 3.8e-6.
constexpr double kNextApart = 4e-6;

// The rows of one degree again, and rows whose decisions sit near a bound: (t − 0.4)² (rest) ± ε
// for ε in small steps over eight decades, the start bound swept over the coefficients' own
// rounding in steps of 1.2, and coefficients placed beside the start bound.
std::vector<Row> twinCasesOfDegree(int d, bool inDouble) {
  std::vector<Row> rows = casesOfDegree(d, inDouble);
  std::mt19937 rng(2000 + d);
  std::uniform_real_distribution<double> root(-0.5, 1.5);
  const double u = inDouble ? 0x1p-53 : 0x1p-24;
  const auto rounded = [&](std::vector<double> c) {
    for (double& v : c) v = inDouble ? v : static_cast<double>(static_cast<float>(v));
    return c;
  };
  const auto largest = [](const std::vector<double>& c) {
    double m = 0.0;
    for (double v : c) m = std::max(m, std::fabs(v));
    return m;
  };
  if (d >= 2) {
    std::vector<double> r(static_cast<std::size_t>(d - 2));
    for (double& x : r) x = root(rng) < 0.5 ? -0.3 - 0.1 * root(rng) : 1.3 + 0.1 * root(rng);
    r.insert(r.begin(), {0.4, 0.4});
    const std::vector<double> tangent = test::fromRoots(r);
    const double sign = tangent[0] > 0 ? 1.0 : -1.0, scale = largest(tangent);
    for (double eps = scale * 1e-9; eps < scale * 1e-1; eps *= 1.25) {
      std::vector<double> c = tangent;
      for (double& v : c) v += sign * eps;
      rows.push_back({rounded(c), 0.0, 1.0, 1e-30});
      for (double& v : c) v -= 2.0 * sign * eps;
      rows.push_back({rounded(c), 0.0, 1.0, 1e-30});
    }
  }
  std::vector<double> r(static_cast<std::size_t>(d));
  for (double& x : r) x = root(rng);
  r[0] = 0.37;
  const std::vector<double> base = rounded(test::fromRoots(r));
  for (double e = u * largest(base); e < 1e4 * u * largest(base); e *= 1.2) rows.push_back({base, 0.0, 1.0, e});
  // Signs on the edge of the start bound e: 1 .. 1 x e, −y e −100 .. −100 (the two coefficients
  // beside a simple root, each certain or not as x, y pass 1: isolated at once, or on the left
  // part of a split at the polygon's zero, which the root lies left of), and
  // x e, − .. − (c_0 beside its bound: a root pinned at lo, or isolated).
  constexpr double kEdge = 1e-6; // far below the coefficients beside it: a root pinned there is steep
  const double ratios[] = {0.35, 0.55, 0.75, 0.9, 1.1, 1.3, 1.6, 2.2};
  if (d >= 3)
    for (const double x : ratios)
      for (const double y : ratios) {
        std::vector<double> c(static_cast<std::size_t>(d) + 1, -100.0); // the root left of the polygon's zero
        const int m = (d - 1) / 2;
        for (int k = 0; k < m; ++k) c[static_cast<std::size_t>(k)] = 1.0;
        c[static_cast<std::size_t>(m)] = x * kEdge;
        c[static_cast<std::size_t>(m) + 1] = -y * kEdge;
        rows.push_back({rounded(c), 0.0, 1.0, kEdge});
      }
  for (const double x : ratios) {
    std::vector<double> c(static_cast<std::size_t>(d) + 1, -1.0);
    c[0] = x * kEdge;
    rows.push_back({rounded(c), 0.0, 1.0, kEdge});
  }
  return rows;
}

void compareTwins(int d, const std::vector<Row>& rows, const std::vector<GpuAnswer>& gpu, bool inDouble, bool local,
                  const char* what, TwinTally& tally) {
  constexpr double kMargin = 1.25; // a decision the twins must share: the same at bounds 1/1.25 .. 1.25 times
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ++tally.rows;
    const CertifiedRoot cpp = cppTwin(rows[i], d, inDouble, local, 1.0);
    const int decision = decisionOf(cpp.certain(), cpp.found);
    const CertifiedRoot lower = cppTwin(rows[i], d, inDouble, local, 1.0 / kMargin);
    const CertifiedRoot upper = cppTwin(rows[i], d, inDouble, local, kMargin);
    // Stable: the same decision, and for a root the same interval it was decided on (`next`, its
    // end: a bound moves it where it changes the step a root is isolated or pinned at).
    const auto same = [&](const CertifiedRoot& r) {
      return decisionOf(r.certain(), r.found) == decision && (decision != 1 || r.next == cpp.next);
    };
    if (!same(lower) || !same(upper)) continue;
    ++tally.stable;
    const GpuAnswer& g = gpu[i];
    const int glsl = decisionOf(g.certain == 1.0f, g.w >= 0.0f);
    if (glsl != decision) {
      ++tally.disagree;
      ADD_FAILURE() << what << " degree " << d << " row " << i << ": GLSL " << glsl << " (w " << g.w << ") but C++ "
                    << decision << " (w " << cpp.w << "), a decision the C++ twin keeps at bounds 1/" << kMargin
                    << " to " << kMargin << " times";
      continue;
    }
    if (decision == 1) {
      ++tally.certainRoots;
      const double apart = std::fabs(static_cast<double>(g.w) - cpp.w);
      tally.worstApart = std::max(tally.worstApart, apart / (static_cast<double>(g.within) + cpp.within));
      EXPECT_LE(apart, static_cast<double>(g.within) + cpp.within + 4.0 * 0x1p-24)
          << what << " degree " << d << " row " << i << ": the twins' roots " << g.w << " and " << cpp.w;
      const double nextApart = std::fabs(static_cast<double>(g.next) - cpp.next);
      tally.worstNext = std::max(tally.worstNext, nextApart);
      EXPECT_LE(nextApart, kNextApart) << what << " degree " << d << " row " << i << ": the twins decided on intervals "
                                       << "ending at " << g.next << " and " << cpp.next;
    }
  }
}

// The certified GLSL finder against its C++ twin, decision by decision, on every row of the
// exactness test and on rows swept across the bounds. Where the C++ twin's decision stays the
// same with every bound 1/1.25 to 1.25 times as large, the GLSL finder's must be the same, and
// two certain roots must lie within their widths of each other. A bound made 2x too small (or
// large) in one twin moves decisions that lie between 1.25 and 2 times, and the test fails.
TEST(CertifiedProbe, GlslFinderDecidesAsItsCppTwin) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  TwinTally inFloat, inDouble;
  for (int d = 1; d <= kMaxDegree; ++d) {
    const bool local = d <= CertifiedFramePlan::kLocalBoundsMaxDegree;
    const std::vector<Row> rows = twinCasesOfDegree(d, false);
    compareTwins(d, rows, runProbe(d, rows, false, local), false, local, "float", inFloat);
    if (major >= 4) {
      const std::vector<Row> doubles = twinCasesOfDegree(d, true);
      compareTwins(d, doubles, runProbe(d, doubles, true, false), true, false, "double", inDouble);
    }
  }
  for (const auto& [name, t] : {std::pair{"float", inFloat}, std::pair{"double", inDouble}})
    std::printf("GLSL against C++ in %s: %d rows, %d stable, %d disagree; %d certain roots, at most %.3f of their "
                "widths apart, their intervals' ends at most %.2g\n",
                name, t.rows, t.stable, t.disagree, t.certainRoots, t.worstApart, t.worstNext);
  // Most decisions are stable, and they cover roots: the comparison has something to compare.
  EXPECT_GT(inFloat.stable, inFloat.rows * 9 / 10);
  EXPECT_GT(inFloat.certainRoots, inFloat.rows / 5);
  if (major >= 4) {
    EXPECT_GT(inDouble.stable, inDouble.rows * 9 / 10);
  }
}

TEST(CertifiedProbe, EveryCertainDecisionOfTheGlslFinderIsExact) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  GLint major = 0;
  gl::gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  // Degrees where the programs change: the loops' splits at 32 steps (31-33), where the bound
  // per coefficient ended before (37, 38), and a spread between.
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
