// The hierarchical frustum form (issue "Speed", lever 1; docs/method.md §9): per screen tile,
// the w-interval that holds every root of every ray through the tile, or none.
//
// Restricting G to a tile's (u, v) range by de Casteljau gives the tile's sub-box coefficients
// g'_ijk; every ray (u, v) of the tile has ray coefficients c_k = Σ_ij B_i B_j g'_ijk, convex
// combinations, so c_k ∈ [min_ij g'_ijk, max_ij g'_ijk]. The ray polynomial lies in the convex
// hull of its control points (k/d, c_k), hence in the hull H of the points (k/d, min_k) and
// (k/d, max_k), and its roots in H ∩ {y = 0} = [w0, w1]: the crossing points of the segments
// between points below and above 0. No such segment: no ray of the tile meets the surface.
// Restricting the tile's coefficients to [w0, w1] and taking the hull again narrows it further
// (Bézier clipping, two rounds).
//
// Exactness: min and max are widened by a bound on the computed g' against the exact
// restriction of the exact frustum form: the CPU stage's error (ρ relative to the ray's scale,
// FrustumForm::stageError, at most ρ max|G|) plus the rounding of the splits (each convex:
// at most 4 (d + 1) u max|G| per split level and axis, u = 2^-53). So a tile marked empty has
// no root of the true g, and a ray's roots in its clip interval all lie in the tile's range:
// restricting the root finder to it changes no answer, and the certified path stays certified.
//
// Tiles are tileSize x tileSize pixels from the top-left corner (the last row and column may
// be smaller); the tree splits each node at a tile boundary near its middle and stops at empty
// nodes, so empty regions cost one hull each.
#pragma once

#include "core/frustum_form.h"

#include <vector>

namespace sc {

struct TileRange {
  double lo = 1.0, hi = 0.0; // w-interval holding every root; empty (lo > hi) where none
  bool empty() const { return !(lo <= hi); }
};

struct TileRanges {
  int tileSize = 0;
  int columns = 0, rows = 0;    // tiles across and down
  std::vector<TileRange> range; // row-major from the top-left tile
  int nodes = 0;                // tree nodes visited (cost)
  const TileRange& at(int p, int q) const {
    return range[static_cast<std::size_t>((q / tileSize) * columns + p / tileSize)];
  }
  // Fraction of tiles with no surface.
  double emptyFraction() const;
};

// The tile size for degree d at which the CPU cost stays near a millisecond (the tree costs
// ~3 (d+1)^4 flops per node).
int defaultTileSize(int degree);

// The tile ranges of form for a width x height image, pixel p's u = (p + 0.5) / width.
// `relativeError`: the CPU stage's error relative to max|G| (stageError() where finite).
TileRanges computeTileRanges(const FrustumForm& form, int width, int height, int tileSize, double relativeError);

// The error term computeTileRanges should be given for form: its measured stage error where it
// has one (certified paths), else 16 times its estimate (plain paths, which certify nothing).
double tileRangeError(const FrustumForm& form);

} // namespace sc
