// The certified path's claims, tested on the CPU twin (core/certified_root.h):
//  1. the float contraction's error stays within E_0 (the bound root.frag starts from), for
//     random frustum forms of every degree 1..40 with coefficients spread over 12 decades;
//  2. a certified answer in float is the exact answer: the first root of polynomials built
//     from known roots (simple, clustered, double, near-touching), rounded to float, agrees
//     with the true first root within δ wherever the float finder says it is certain;
//  3. float-float's building blocks are error-free where they claim to be.
#include "core/bernstein.h"
#include "core/certified_root.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace sc {
namespace {

TEST(FloatFloat, TwoSumAndTwoProdAreExact) {
  const FloatFloat s = ff::twoSum(1.0f, 1e-8f);
  EXPECT_EQ(s.hi, 1.0f);
  EXPECT_EQ(static_cast<double>(s.hi) + static_cast<double>(s.lo), 1.0 + static_cast<double>(1e-8f));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(-1e3f, 1e3f);
  for (int i = 0; i < 10000; ++i) {
    const float a = x(rng), b = x(rng);
    const FloatFloat p = ff::twoProd(a, b);
    EXPECT_EQ(static_cast<double>(p.hi) + static_cast<double>(p.lo), static_cast<double>(a) * b);
    const FloatFloat q = ff::twoSum(a, b);
    EXPECT_EQ(static_cast<double>(q.hi) + static_cast<double>(q.lo), static_cast<double>(a) + b);
  }
}

TEST(FloatFloat, MultiplyAddWithinItsUnit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const FloatFloat a = FloatFloat::fromDouble(x(rng)), b = FloatFloat::fromDouble(x(rng)),
                     c = FloatFloat::fromDouble(x(rng));
    const double exact = static_cast<double>(a) * static_cast<double>(b) + static_cast<double>(c);
    const double scale = std::fabs(static_cast<double>(a) * static_cast<double>(b)) + std::fabs(static_cast<double>(c));
    EXPECT_LE(std::fabs(static_cast<double>(a * b + c) - exact), kFloatFloatUnit * scale);
  }
}

// A random frustum form of degree d (coefficients over 12 decades, both signs) and the weights
// M_pi, N_qj of one pixel: what the contraction bounds below are tested on.
struct RandomRay {
  std::vector<double> g, m, nq;
};
RandomRay randomRay(int d, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), exponent(-6.0, 6.0);
  const std::size_t n = static_cast<std::size_t>(d) + 1;
  RandomRay r{std::vector<double>(n * n * n), std::vector<double>(n), std::vector<double>(n)};
  for (double& v : r.g) v = (unit(rng) - 0.5) * std::pow(10.0, exponent(rng));
  bernsteinBasis(d, unit(rng), r.m.data());
  bernsteinBasis(d, unit(rng), r.nq.data());
  return r;
}

// ĉ_k = fl(Σ_j N_qj fl(Σ_i M_pi ĝ_ijk)) in float, as column.frag and contract.glsl compute it,
// against c_k in double: |ĉ_k − c_k| <= E_k = x a_k + y max_k a_k, (x, y) = contractedBoundUnits
// (the GPU's uBoundUnit), with a_k = fl(Σ_j N_qj B_pjk) summed in float as boundContract
// (lib/contract.glsl) sums it, and B_pjk = Σ_i M_pi |g_ijk| rounded up to float
// (GpuRenderer::computeBound). In every other trial ĝ carries an error of ρ = 1e-4 of each entry,
// all of one sign (the stage's error at its worst, as FrustumForm::stageError bounds it, and
// above float's rounding): then y's ρ is what covers it.
TEST(CertifiedBound, FloatContractionStaysWithinTheBound) {
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int d = 1; d <= 40; ++d) {
    const int n = d + 1;
    for (int trial = 0; trial < 20; ++trial) {
      const RandomRay ray = randomRay(d, rng);
      const std::vector<double>& g = ray.g;
      const double rho = trial % 2 == 1 ? 1e-4 : 0.0;
      const BoundUnits units = contractedBoundUnits(d, kFloatUnit, rho);
      const std::vector<double>& m = ray.m;
      const std::vector<double>& nq = ray.nq;
      std::vector<float> a(static_cast<std::size_t>(n), 0.0f);
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          double b = 0.0;
          for (int i = 0; i < n; ++i)
            b += m[static_cast<std::size_t>(i)] * std::fabs(g[static_cast<std::size_t>((i * n + j) * n + k)]) * (1.0 + rho);
          a[static_cast<std::size_t>(k)] +=
              static_cast<float>(nq[static_cast<std::size_t>(j)]) * static_cast<float>(b * (1.0 + 0x1p-23));
        }
      const double largestA = *std::max_element(a.begin(), a.end());
      for (int k = 0; k < n; ++k) {
        float cf = 0.0f;
        double c = 0.0;
        for (int j = 0; j < n; ++j) {
          float t = 0.0f;
          double td = 0.0;
          for (int i = 0; i < n; ++i) {
            const double gv = g[static_cast<std::size_t>((i * n + j) * n + k)];
            t += static_cast<float>(m[static_cast<std::size_t>(i)]) * static_cast<float>(gv + rho * std::fabs(gv));
            td += m[static_cast<std::size_t>(i)] * gv;
          }
          cf += static_cast<float>(nq[static_cast<std::size_t>(j)]) * t;
          c += nq[static_cast<std::size_t>(j)] * td;
        }
        const double err = std::fabs(static_cast<double>(cf) - c);
        const double bound = units.contraction * a[static_cast<std::size_t>(k)] + units.stage * largestA;
        worst = std::max(worst, err / bound);
        ASSERT_LE(err, bound) << "degree " << d << " k " << k;
      }
    }
  }
  std::printf("worst float contraction error: %.3f of the bound\n", worst);
}

// The float path's start from the CPU's banded columns: tests/column_bands_test.cpp.

// Bernstein coefficients on [0, 1] of scale * Π (t - r_i).
std::vector<double> fromRoots(const std::vector<double>& roots, double scale) {
  std::vector<double> c{scale};
  for (double r : roots) {
    // (t - r) = (1 - r) B^1_1 - r B^1_0; multiply degree-m c by it (degree elevation by product).
    const int m = static_cast<int>(c.size()) - 1;
    std::vector<double> out(static_cast<std::size_t>(m + 2), 0.0);
    for (int i = 0; i <= m; ++i) {
      const double wi = c[static_cast<std::size_t>(i)];
      out[static_cast<std::size_t>(i)] += wi * (-r) * (m + 1 - i) / (m + 1);
      out[static_cast<std::size_t>(i + 1)] += wi * (1 - r) * (i + 1) / (m + 1);
    }
    c = out;
  }
  return c;
}

// Polynomials with known first roots (simple, clustered, nearly double, near-touching, and
// ones whose coefficients grow over decades, as a ray's do toward the frustum's far end: six
// roots at -1/30 scale c_k by up to 31^6), rounded to float, through the float finder with the
// bound `bounds` gives them. Wherever it says certain, its answer is the exact one.
struct Certified {
  int certain = 0, total = 0;
};

template <class Finder> Certified certainAnswersAreExact(const Finder& finder) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  CertifiedOptions opt;
  Certified count;
  for (int trial = 0; trial < 5000; ++trial) {
    const int d = 2 + trial % 30;
    std::vector<double> roots;
    const int kind = trial % 5;
    if (kind == 4 && d < 8) continue;
    for (int i = 0; i < d - (kind == 4 ? 6 : 0); ++i) roots.push_back(unit(rng) * 3.0 - 1.0); // many outside [0, 1]
    if (kind == 1) roots[1] = roots[0] + 1e-5 * unit(rng);                                    // a cluster
    if (kind == 2) roots[1] = roots[0] + 1e-7;                                                // nearly a double root
    if (kind == 4) roots.insert(roots.end(), 6, -1.0 / 30.0);
    std::vector<double> c = fromRoots(roots, 1.0);
    if (kind == 3) c[0] += 1e-4 * std::fabs(c[0]) + 1e-6; // lifted: near-touching
    // The exact first root in [0, 1]: the smallest given root there; for the lifted polynomial,
    // by a dense sign scan and bisection.
    double exact = -1.0;
    if (kind != 3)
      for (double r : roots)
        if (r >= 0.0 && r <= 1.0 && (exact < 0.0 || r < exact)) exact = r;
    double prev = evaluateBernsteinDeCasteljau(c.data(), d, 0.0);
    for (int s = 1; s <= 20000 && exact < 0.0 && kind == 3; ++s) {
      const double t = s / 20000.0, v = evaluateBernsteinDeCasteljau(c.data(), d, t);
      if ((v > 0) != (prev > 0) || v == 0.0) {
        double lo = (s - 1) / 20000.0, hi = t;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          const double vm = evaluateBernsteinDeCasteljau(c.data(), d, mid);
          if ((vm > 0) == (prev > 0)) lo = mid;
          else hi = mid;
        }
        exact = 0.5 * (lo + hi);
      }
      prev = v;
    }
    std::vector<float> cf(c.begin(), c.end());
    const CertifiedRoot r = finder(cf, c, d, opt);
    ++count.total;
    if (!r.certain()) continue;
    ++count.certain;
    EXPECT_EQ(r.found, exact >= 0.0) << "trial " << trial << " degree " << d << " kind " << kind;
    if (r.found) {
      EXPECT_NEAR(r.w, exact, opt.positionWidth + 1e-4) << "trial " << trial << " degree " << d;
    }
  }
  return count;
}

// One bound for all coefficients: float's rounding of the largest. Its count, once.
const Certified& uniformBoundCount() {
  static const Certified count = certainAnswersAreExact(
      [](const std::vector<float>& cf, const std::vector<double>& c, int d, const CertifiedOptions& opt) {
        double maxAbs = 0.0;
        for (double v : c) maxAbs = std::max(maxAbs, std::fabs(v));
        return certifiedFirstRoot(cf.data(), d, 0.0, 1.0, kFloatUnit * maxAbs, opt);
      });
  return count;
}

TEST(CertifiedRoot, CertainAnswersAreExact) {
  const Certified& n = uniformBoundCount();
  std::printf("uniform bound: %d of %d rays certain in float\n", n.certain, n.total);
  EXPECT_GT(n.certain, n.total / 2);
}

// A bound per coefficient (the shaders' LocalBound): float's rounding of each. It decides
// more rays, and what it decides is as exact.
TEST(CertifiedRoot, PerCoefficientBoundsAreExactAndDecideMore) {
  const Certified local = certainAnswersAreExact(
      [](const std::vector<float>& cf, const std::vector<double>& c, int d, const CertifiedOptions& opt) {
        std::vector<double> bounds(c.size());
        for (std::size_t k = 0; k < c.size(); ++k) bounds[k] = kFloatUnit * std::fabs(c[k]);
        return certifiedFirstRoot(cf.data(), d, 0.0, 1.0, bounds.data(), opt);
      });
  const Certified& uniform = uniformBoundCount();
  std::printf("per-coefficient bounds: %d of %d rays certain in float (one bound: %d)\n", local.certain, local.total,
              uniform.certain);
  EXPECT_GT(local.certain, uniform.certain);
}

// mostSignChanges against every assignment of +, - and 0 to the uncertain coefficients
// (|c_k| <= E_k), on all 3^8 sign patterns of degree 7 (a certain +, a certain -, uncertain);
// and isolatedBySigns, the finders' test, against a bracket whose worst case is one change.
TEST(CertifiedRoot, MostSignChangesIsTheWorstCaseOverTheUncertainSigns) {
  constexpr int d = 7, n = d + 1;
  certified::LocalBound<float, kMaxBernsteinDegree + 1> bound;
  for (int k = 0; k < n; ++k) bound.e[static_cast<std::size_t>(k)] = 0.5;
  int patterns = 0, isolating = 0;
  for (int code = 0; code < 2187; ++code) { // the kinds of c_0 .. c_6 in base 3; high: c_7's
    for (int high = 0; high < 3; ++high) {
      int kinds[n], rest = code;
      for (int k = 0; k < d; ++k, rest /= 3) kinds[k] = rest % 3;
      kinds[d] = high;
      float c[n];
      for (int k = 0; k < n; ++k) c[k] = kinds[k] == 0 ? 1.0f : kinds[k] == 1 ? -1.0f : 0.25f; // 2: uncertain
      int worst = 0;
      for (int pick = 0; pick < 6561; ++pick) { // every sign of the uncertain ones: -1, 0, +1
        int last = 0, changes = 0, r = pick;
        for (int k = 0; k < n; ++k, r /= 3) {
          const int s = kinds[k] == 0 ? 1 : kinds[k] == 1 ? -1 : r % 3 - 1;
          if (s != 0 && last != 0 && s != last) ++changes;
          if (s != 0) last = s;
        }
        worst = std::max(worst, changes);
      }
      ASSERT_EQ(certified::mostSignChanges(c, d, bound), worst) << "pattern " << code << " " << high;
      // What the finders test for isolation: a bracket (c_0, c_d certain, opposite) whose worst is 1.
      const bool bracket = kinds[0] != 2 && kinds[d] != 2 && kinds[0] != kinds[d];
      ASSERT_EQ(certified::isolatedBySigns(c, d, bound), bracket && worst == 1) << "pattern " << code << " " << high;
      isolating += bracket && worst == 1 ? 1 : 0;
      ++patterns;
    }
  }
  EXPECT_EQ(patterns, 6561);
  // c_0's sign, then the change: between two certain neighbours (7 places) or across one uncertain
  // coefficient (6).
  EXPECT_EQ(isolating, 2 * (7 + 6));
}

// A ray whose polygon crosses zero at a coefficient within its bound (an Endraß octic ray at
// 512², restricted to its clip interval; c_1 = 8.8e-6 after two splits, bound 2.7e-5): one root
// for every exact c within the bounds, so the float finder certifies it, at the root double
// finds.
TEST(CertifiedRoot, AnUncertainCoefficientBesideTheSignChangeStillIsolates) {
  const double c[] = {7.67898, -30.8385, -39.5249, -29.0434, -4.53151, 37.2543, 91.1916, 111.269, 94.0243};
  float cf[9];
  double bounds[9], zero[9];
  for (int k = 0; k < 9; ++k) {
    cf[k] = static_cast<float>(c[k]);
    bounds[k] = 2.0 * kFloatUnit * std::fabs(c[k]);
    zero[k] = 0.0;
  }
  const CertifiedOptions opt{4e-6, 4e-4, 64};
  const CertifiedRoot f = certifiedFirstRoot(cf, 8, 0.0, 1.0, bounds, opt);
  const CertifiedRoot exact = certifiedFirstRoot(c, 8, 0.0, 1.0, zero, {1e-12, 1e-10, 200});
  ASSERT_TRUE(exact.certain() && exact.found);
  EXPECT_TRUE(f.certain());
  EXPECT_TRUE(f.found);
  EXPECT_NEAR(f.w, exact.w, opt.positionWidth);
}

} // namespace
} // namespace sc
