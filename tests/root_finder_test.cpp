// The first-root finder on the hard cases of docs/method.md §5: simple, double and clustered
// roots, no root, roots at the interval ends, huge coefficient spread.
#include "core/bernstein.h"
#include "core/root_finder.h"
#include "support/bernstein_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace sc {
namespace {

using test::fromRoots;

RootResult<double> first(const std::vector<double>& c, double a = 0, double b = 1) {
  return firstRoot(c.data(), static_cast<int>(c.size()) - 1, a, b);
}

// The Newton step limit read off the exponent equals the halvings it counts: the least h with
// 2^-h <= tol, plus 4, at powers of two (the edge), just beside them and at random widths.
TEST(RootFinder, NewtonStepLimitCountsHalvings) {
  const auto halvings = [](double tol) {
    int h = 0;
    for (double width = 1.0; width > tol && h < 1100; width *= 0.5) ++h;
    return h + 4;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-60.0, 0.5);
  std::vector<double> tols{1.0, 2.0, 0.5, 1e-6, 1e-12, 1e-300, 5e-324, 0.75};
  for (int e = 0; e <= 70; ++e) {
    const double p = std::ldexp(1.0, -e);
    tols.insert(tols.end(), {p, std::nextafter(p, 0.0), std::nextafter(p, 1.0)});
  }
  for (int i = 0; i < 2000; ++i) tols.push_back(std::pow(2.0, exponent(rng)));
  for (double tol : tols) EXPECT_EQ(newtonStepLimit(tol), halvings(tol)) << tol;
}

TEST(RootFinder, SimpleRootsFirstOneWins) {
  const auto r = first(fromRoots({0.7, 0.3, 0.9}));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.w, 0.3, 1e-12);
}

TEST(RootFinder, NoRootMeansNoHit) {
  EXPECT_FALSE(first(fromRoots({1.5, -0.5, 2.0})).found);
  EXPECT_FALSE(first({1.0, 2.0, 0.5, 3.0}).found);
}

TEST(RootFinder, DoubleRootTangentRay) {
  const auto r = first(fromRoots({0.4, 0.4, 0.8}));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.w, 0.4, 1e-6);
  // Just missing (positive minimum): no hit.
  std::vector<double> lifted = fromRoots({0.4, 0.4});
  for (double& v : lifted) v += 1e-3;
  EXPECT_FALSE(first(lifted).found);
}

TEST(RootFinder, QuadrupleAndClusteredRoots) {
  const auto quad = first(fromRoots({0.55, 0.55, 0.55, 0.55, 0.1 - 1.0}));
  ASSERT_TRUE(quad.found);
  EXPECT_NEAR(quad.w, 0.55, 1e-3);
  const auto cluster = first(fromRoots({0.5001, 0.5, 0.5002, 0.9, 0.2 + 1.0}));
  ASSERT_TRUE(cluster.found);
  EXPECT_NEAR(cluster.w, 0.5, 1e-9);
}

TEST(RootFinder, RestrictedToTheClipInterval) {
  const auto c = fromRoots({0.2, 0.6});
  const auto r = first(c, 0.3, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.w, 0.6, 1e-12);
  EXPECT_FALSE(first(c, 0.65, 1.0).found);
  EXPECT_FALSE(first(c, 0.5, 0.5).found) << "empty interval";
}

TEST(RootFinder, RootAtTheInterval) {
  const auto r = first(fromRoots({0.0, 0.5}));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.w, 0.0, 1e-12);
}

TEST(RootFinder, HugeCoefficientSpreadAndHighDegree) {
  std::vector<double> roots{0.123456};
  for (int i = 0; i < 39; ++i) roots.push_back(1.2 + 0.05 * i);
  const auto r = first(fromRoots(roots, 1e12));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.w, 0.123456, 1e-10);
}

TEST(RootFinder, NeverMissesTheFirstOfRandomRoots) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int d = 1 + trial % 12;
    std::vector<double> roots(static_cast<std::size_t>(d));
    for (double& r : roots) r = u(rng);
    double expected = 2.0;
    for (double r : roots)
      if (r >= 0.0 && r <= 1.0) expected = std::min(expected, r);
    const auto res = first(fromRoots(roots));
    // Roots closer together than 1e-6 are legitimately ambiguous; skip those draws.
    bool clustered = false;
    for (double a : roots)
      for (double b : roots) clustered |= (&a != &b && a != b && std::fabs(a - b) < 1e-6);
    if (clustered) continue;
    ++checked;
    if (expected > 1.0) {
      EXPECT_FALSE(res.found) << "trial " << trial;
    } else {
      ASSERT_TRUE(res.found) << "trial " << trial;
      EXPECT_NEAR(res.w, expected, 1e-9) << "trial " << trial << " degree " << d;
    }
  }
  EXPECT_GT(checked, 2900);
}

} // namespace
} // namespace sc
