// The hierarchical frustum form's tile ranges (core/tile_ranges.h): on every gallery surface,
// every sign change of every ray, computed without the tiles (the ray from G in double-double),
// lies inside its tile's range, and no ray of an empty tile has one. And the ranges do prune:
// tiles with no surface and ranges shorter than [0, 1] on surfaces that leave room.
#include "core/expr/polynomial.h"
#include "core/tile_ranges.h"
#include "support/gallery.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace sc {
namespace {

constexpr int kSize = 64;
constexpr int kTile = 8;
constexpr int kGrid = 400; // samples of each ray on [0, 1]

struct Checked {
  long long signChanges = 0, outside = 0;
  double rangeSum = 0.0;
  int tiles = 0;
};

// The ray's sign changes on a grid, where both samples are clear of the double-double rounding
// of the ray coefficients (relative 1e-25 of their largest, far below any decision here).
Checked checkRays(const FrustumForm& form, const TileRanges& tiles) {
  Checked c;
  const int d = form.degree();
  std::array<DoubleDouble, kMaxBernsteinDegree + 1> ray{};
  std::array<double, kMaxBernsteinDegree + 1> coefficients{};
  for (int q = 0; q < kSize; ++q)
    for (int p = 0; p < kSize; ++p) {
      form.extendedRay((p + 0.5) / kSize, (q + 0.5) / kSize, ray.data());
      double scale = 0.0;
      for (int k = 0; k <= d; ++k) {
        coefficients[static_cast<std::size_t>(k)] = static_cast<double>(ray[static_cast<std::size_t>(k)]);
        scale = std::max(scale, std::fabs(coefficients[static_cast<std::size_t>(k)]));
      }
      const double clear = 1e-12 * scale;
      const TileRange& range = tiles.at(p, q);
      double previous = evaluateBernstein(coefficients.data(), d, 0.0);
      for (int s = 1; s <= kGrid; ++s) {
        const double w = static_cast<double>(s) / kGrid;
        const double value = evaluateBernstein(coefficients.data(), d, w);
        if (std::fabs(value) > clear && std::fabs(previous) > clear && (value > 0) != (previous > 0)) {
          ++c.signChanges;
          // A root lies in [w - 1/kGrid, w]: that interval must meet the range.
          if (range.empty() || w < range.lo || w - 1.0 / kGrid > range.hi) ++c.outside;
        }
        if (std::fabs(value) > clear) previous = value;
      }
    }
  for (const TileRange& r : tiles.range) {
    c.rangeSum += r.empty() ? 0.0 : r.hi - r.lo;
    ++c.tiles;
  }
  return c;
}

TEST(TileRanges, HoldEveryRootOfEveryRayOnTheGallery) {
  std::printf("%-24s %3s %8s %8s %8s %8s\n", "surface", "deg", "changes", "outside", "empty", "range");
  long long outside = 0;
  int pruned = 0, surfaces = 0;
  for (const Scene& scene : test::loadGallery()) {
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    const RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
    FrustumForm form;
    RenderStats stats;
    runCpuStage(req, form, stats, true);
    const TileRanges tiles = computeTileRanges(form, kSize, kSize, kTile, tileRangeError(form));
    const Checked c = checkRays(form, tiles);
    std::printf("%-24s %3d %8lld %8lld %7.1f%% %8.3f\n", scene.name.c_str(), bound.degree, c.signChanges, c.outside,
                100.0 * tiles.emptyFraction(), c.rangeSum / c.tiles);
    EXPECT_EQ(c.outside, 0) << scene.name;
    EXPECT_GT(c.signChanges, 0) << scene.name;
    outside += c.outside;
    pruned += tiles.emptyFraction() > 0.0 || c.rangeSum / c.tiles < 0.9;
    ++surfaces;
  }
  EXPECT_EQ(outside, 0);
  // Most gallery views leave tiles beside the surface or depths in front of it.
  EXPECT_GT(pruned, surfaces / 2);
}

// A sphere seen from outside: the tiles off its silhouette are empty, and the others hold its
// front and back within the frustum.
TEST(TileRanges, EmptyBesideASphere) {
  const expr::BoundFormula bound = expr::compileFormula("x^2+y^2+z^2-1", {});
  const expr::Tape tape(bound.folded);
  Scene scene;
  scene.clip.radius = 3.0;
  const RenderRequest req = test::galleryRequest(scene, tape, 2, kSize);
  FrustumForm form;
  RenderStats stats;
  runCpuStage(req, form, stats, true);
  const TileRanges tiles = computeTileRanges(form, kSize, kSize, kTile, tileRangeError(form));
  EXPECT_GT(tiles.emptyFraction(), 0.2);
  EXPECT_LT(tiles.emptyFraction(), 0.9);
  const TileRange& centre = tiles.at(kSize / 2, kSize / 2);
  ASSERT_FALSE(centre.empty());
  EXPECT_GT(centre.lo, 0.0);
  EXPECT_LT(centre.hi, 1.0);
  const Checked c = checkRays(form, tiles);
  EXPECT_EQ(c.outside, 0);
}

} // namespace
} // namespace sc
