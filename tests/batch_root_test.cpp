// The lockstep finder (render/cpu/batch_root.h) on every Highway target this CPU supports,
// against the scalar certified finder (core/certified_root.h), which stays the reference: the
// same answer, bit for bit, for every ray (found, w, next, certainty, touching, steps).
// The rays: polynomials of degree 1..40 with known roots (simple, clustered, nearly double,
// touching, coefficients over decades, none in the interval), on sub-intervals of [0, 1] and
// bounds from 0 to a certain sign nowhere, in batches whose length is no multiple of a vector.
#include "core/frustum_form.h"
#include "render/cpu/batch_root.h"
#include "support/bernstein_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace sc {
namespace {

struct Batch {
  int degree = 0;
  std::vector<double> c, a, b, bound; // c: SoA, coefficient k of ray r at c[k * count + r]
  int count() const { return static_cast<int>(a.size()); }
  cpu::RayBatch view() const { return {degree, count(), count(), c.data(), a.data(), b.data(), bound.data()}; }
  std::vector<double> ray(int r) const {
    std::vector<double> out(static_cast<std::size_t>(degree + 1));
    for (int k = 0; k <= degree; ++k) out[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k * count() + r)];
    return out;
  }
};

Batch makeBatch(int degree, int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> rays;
  Batch batch;
  batch.degree = degree;
  for (int r = 0; r < count; ++r) {
    const int kind = r % 7;
    std::vector<double> roots;
    for (int i = 0; i < degree; ++i) roots.push_back(unit(rng) * 3.0 - 1.0);
    if (kind == 1 && degree >= 2) roots[1] = roots[0] + 1e-5 * unit(rng); // a cluster
    if (kind == 2 && degree >= 2) roots[1] = roots[0] + 1e-9;             // nearly a double root
    if (kind == 3 && degree >= 2) roots[1] = roots[0];                    // touching
    if (kind == 4)
      for (double& x : roots) x = -0.5 - unit(rng); // no root in [0, 1]: decades of growth
    std::vector<double> c = test::fromRoots(roots, unit(rng) < 0.5 ? 1.0 : -3.0);
    double maxAbs = 0.0;
    for (double v : c) maxAbs = std::max(maxAbs, std::fabs(v));
    // Intervals: all of [0, 1], a part, an empty one; bounds: the double rounding of max|c|
    // (as the CPU renderer's), none, a large one, an infinite one.
    double a = 0.0, b = 1.0;
    if (r % 3 == 1) {
      a = 0.3 * unit(rng);
      b = a + (1.0 - a) * unit(rng);
    }
    if (r % 29 == 5) b = a; // empty
    double e = 64.0 * 0x1p-53 * maxAbs;
    if (r % 11 == 3) e = 0.0;
    if (r % 13 == 4) e = 1e-3 * maxAbs;
    if (r % 31 == 7) e = std::numeric_limits<double>::infinity();
    rays.push_back(c);
    batch.a.push_back(a);
    batch.b.push_back(b);
    batch.bound.push_back(e);
  }
  batch.c.resize(static_cast<std::size_t>((degree + 1) * count));
  for (int r = 0; r < count; ++r)
    for (int k = 0; k <= degree; ++k)
      batch.c[static_cast<std::size_t>(k * count + r)] = rays[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
  return batch;
}

TEST(BatchRoot, EveryTargetGivesTheScalarFindersAnswersBitForBit) {
  const std::vector<std::int64_t> targets = cpu::batchTargets();
  ASSERT_FALSE(targets.empty());
  std::printf("Highway targets here:");
  for (std::int64_t t : targets) std::printf(" %s", cpu::batchTargetName(t).c_str());
  std::printf("; dispatched: %s\n", cpu::batchTargetName().c_str());
  std::mt19937 rng(3);
  const CertifiedOptions opt{1e-9, 1e-6, 200};
  int found = 0, uncertain = 0, total = 0;
  for (int degree = 1; degree <= 40; ++degree) {
    const Batch batch = makeBatch(degree, 61, rng);
    std::vector<CertifiedRoot> expected;
    for (int r = 0; r < batch.count(); ++r) {
      const std::vector<double> c = batch.ray(r);
      expected.push_back(certifiedFirstRoot(c.data(), degree, batch.a[static_cast<std::size_t>(r)],
                                            batch.b[static_cast<std::size_t>(r)],
                                            batch.bound[static_cast<std::size_t>(r)], opt));
      found += expected.back().found;
      uncertain += !expected.back().certain();
      ++total;
    }
    for (std::int64_t target : targets) {
      std::vector<CertifiedRoot> got(static_cast<std::size_t>(batch.count()));
      EXPECT_EQ(cpu::firstRootsBatchOn(target, batch.view(), opt, got.data()), cpu::batchTargetName(target));
      for (int r = 0; r < batch.count(); ++r) {
        const CertifiedRoot& e = expected[static_cast<std::size_t>(r)];
        const CertifiedRoot& g = got[static_cast<std::size_t>(r)];
        const std::string where =
            cpu::batchTargetName(target) + " degree " + std::to_string(degree) + " ray " + std::to_string(r);
        EXPECT_EQ(g.found, e.found) << where;
        EXPECT_EQ(g.certain(), e.certain()) << where;
        EXPECT_EQ(g.touching, e.touching) << where;
        EXPECT_EQ(g.steps, e.steps) << where;
        // Bit for bit (NaN never occurs: w and next are -1 where undefined).
        EXPECT_EQ(g.w, e.w) << where;
        EXPECT_EQ(g.next, e.next) << where;
        EXPECT_EQ(g.within, e.within) << where;
      }
    }
  }
  std::printf("%d rays: %d with a root, %d uncertain\n", total, found, uncertain);
  // The cases reach every kind of answer.
  EXPECT_GT(found, total / 4);
  EXPECT_GT(uncertain, 40);
  EXPECT_LT(uncertain, total / 3);
}

// The row contraction and a hit's gradient coefficients on every target against the scalar
// loops they replace (the same sums in the same order), bit for bit, at widths and degrees that
// are no multiple of a vector.
TEST(BatchRoot, EveryTargetContractsAsTheScalarLoopsDo) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> x(-1.0, 1.0);
  for (int d : {1, 6, 12, 23, 40}) {
    const int n = d + 1, width = 37 + d;
    const PixelBasis m = makePixelBasis(width, d);
    std::vector<double> s(static_cast<std::size_t>(n * n)), beta(static_cast<std::size_t>(n));
    for (double& v : s) v = x(rng) * std::pow(10.0, 6.0 * x(rng));
    for (double& v : beta) v = std::fabs(x(rng));
    const double factor = 3e-15;
    const std::size_t stride = static_cast<std::size_t>(m.stride);
    for (std::int64_t target : cpu::batchTargets()) {
      std::vector<double> c(stride * n, -7.0), bound(stride, -7.0);
      cpu::contractRaysOn(
          target, {n, width, stride, s.data(), m.transposed.data(), beta.data(), factor, c.data(), bound.data()});
      for (int p = 0; p < width; ++p) {
        const double* mp = m.row(p);
        // The gradient's coefficients of this pixel (S' = S reversed, for a second matrix).
        std::vector<double> ds(s.rbegin(), s.rend()), cu(static_cast<std::size_t>(n)), cv(cu);
        cpu::contractGradientOn(target, n, mp, m.derivativeRow(p), s.data(), ds.data(), cu.data(), cv.data());
        for (int k = 0; k < n; ++k) {
          double u = 0.0, v = 0.0;
          for (int i = 0; i < n; ++i) {
            u += m.derivativeRow(p)[i] * s[static_cast<std::size_t>(i * n + k)];
            v += mp[i] * ds[static_cast<std::size_t>(i * n + k)];
          }
          EXPECT_EQ(cu[static_cast<std::size_t>(k)], u) << cpu::batchTargetName(target) << " degree " << d;
          EXPECT_EQ(cv[static_cast<std::size_t>(k)], v) << cpu::batchTargetName(target) << " degree " << d;
        }
        double sum = 0.0;
        for (int i = 0; i < n; ++i) sum += mp[i] * beta[static_cast<std::size_t>(i)];
        EXPECT_EQ(bound[static_cast<std::size_t>(p)], factor * sum * (1.0 + 1e-6)) << cpu::batchTargetName(target);
        for (int k = 0; k < n; ++k) {
          double ck = 0.0;
          for (int i = 0; i < n; ++i) ck += mp[i] * s[static_cast<std::size_t>(i * n + k)];
          EXPECT_EQ(c[k * stride + p], ck) << cpu::batchTargetName(target) << " degree " << d << " pixel " << p;
        }
      }
    }
  }
}

} // namespace
} // namespace sc
