// The frustum-form CPU renderer against the independent ray oracle on every gallery surface
// at 128x128: hit/miss agreement on at least 99.9% of pixels, and on pixels both hit, world
// positions within kPositionTolerance of the clip radius on at least 99.9% of them.
//
// Why neither is exact: pixels whose ray grazes the surface (silhouettes, tangent rays at
// singular curves) have a first root of even multiplicity; whether such a root exists at all
// is decided at the rounding level, differently by the two root finders. Elsewhere both find
// the same simple root and agree to ~1e-10 of the radius.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "render/cpu/cpu_renderer.h"
#include "support/gallery.h"
#include "support/ray_oracle.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cstdio>

namespace sc {
namespace {

constexpr int kSize = 128;
constexpr double kMinAgreement = 0.999;
constexpr double kPositionTolerance = 1e-6; // relative to the clip radius

TEST(Agreement, FrustumFormMatchesTheRayOracleOnTheGallery) {
  std::printf("%-24s %3s %7s %7s %8s %10s %12s %12s\n", "surface", "deg", "hits", "oracle", "hit/miss", "pos-agree",
              "max err/R", "median err/R");
  int failures = 0;
  for (const Scene& scene : test::loadGallery()) {
    const expr::BoundFormula bound = expr::compileFormula(scene.formula, scene.parameterValues());
    const expr::Tape tape(bound.folded);
    const RenderRequest req = test::galleryRequest(scene, tape, bound.degree, kSize);
    CpuRenderer renderer;
    const RenderResult result = renderer.render(req);
    const test::RayOracle oracle(bound.folded, bound.degree, req.camera, req.clip, kSize, kSize);

    int agree = 0, bothHit = 0, closeEnough = 0, frustumHits = 0, oracleHits = 0;
    double maxErr = 0;
    std::vector<double> errs;
    for (int q = 0; q < kSize; ++q)
      for (int p = 0; p < kSize; ++p) {
        const test::OracleHit o = oracle.trace(p, q);
        const bool h = result.surface.hit(p, q);
        frustumHits += h;
        oracleHits += o.hit;
        agree += h == o.hit;
        if (!(h && o.hit)) continue;
        ++bothHit;
        const std::size_t i = 3 * (static_cast<std::size_t>(q) * kSize + p);
        const glm::dvec3 pos(result.surface.position[i], result.surface.position[i + 1],
                             result.surface.position[i + 2]);
        const double err = glm::length(pos - o.position) / scene.clip.radius;
        errs.push_back(err);
        maxErr = std::max(maxErr, err);
        closeEnough += err <= kPositionTolerance;
      }
    std::sort(errs.begin(), errs.end());
    const double hitMiss = static_cast<double>(agree) / (kSize * kSize);
    const double posAgree = bothHit ? static_cast<double>(closeEnough) / bothHit : 1.0;
    std::printf("%-24s %3d %7d %7d %7.3f%% %9.3f%% %12.2e %12.2e\n", scene.name.c_str(), bound.degree, frustumHits,
                oracleHits, 100 * hitMiss, 100 * posAgree, maxErr, errs.empty() ? 0.0 : errs[errs.size() / 2]);
    std::fflush(stdout);
    EXPECT_GE(hitMiss, kMinAgreement) << scene.name;
    EXPECT_GE(posAgree, kMinAgreement) << scene.name;
    EXPECT_GT(oracleHits, 0) << scene.name << ": the oracle sees no surface at all";
    failures += hitMiss < kMinAgreement || posAgree < kMinAgreement;
  }
  std::printf("%d surfaces outside the tolerances\n", failures);
}

} // namespace
} // namespace sc
