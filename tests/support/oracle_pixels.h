// A render's surface buffers against the exact oracle (support/exact_oracle.h), pixel by pixel:
// the walk the oracle tests score from (degree_oracle_test.cpp, deep_zoom_test.cpp).
#pragma once

#include "render/render_types.h"
#include "support/exact_oracle.h"

#include <glm/vec3.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace sc::test {

// An unambiguous pixel: whether the oracle and the render hit, and where both hit, the oracle's
// hit and the render's (world points); i its index q width + p.
struct OraclePixel {
  std::size_t i = 0;
  bool truth = false, hit = false;
  glm::dvec3 exact{0.0}, got{0.0};
};

// visit(const OraclePixel&) for every pixel the oracle does not call ambiguous, row by row;
// pixel p's ray at u = (p + 0.5) / width, as the renderers take it.
template <class Visit>
void forEachUnambiguous(const SurfaceBuffers& s, const std::vector<ExactHit>& truth, const FrustumMap& map, int width,
                        int height, Visit visit) {
  for (int q = 0; q < height; ++q)
    for (int p = 0; p < width; ++p) {
      OraclePixel px;
      px.i = static_cast<std::size_t>(q) * width + p;
      const ExactHit& t = truth[px.i];
      if (t.ambiguous) continue;
      px.truth = t.hit;
      px.hit = !std::isnan(s.depth[px.i]);
      if (px.truth && px.hit) {
        px.exact = map.worldFromFrustum((p + 0.5) / width, (q + 0.5) / height, t.w);
        px.got = glm::dvec3(s.position[3 * px.i], s.position[3 * px.i + 1], s.position[3 * px.i + 2]);
      }
      visit(px);
    }
}

} // namespace sc::test
