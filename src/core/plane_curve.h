// A plane curve f(x, y) = 0 drawn as a line `width` pixels wide, each pixel decided with
// certainty where it can be: a pixel is ink where the curve meets the square of side
// (π / 4) width about its centre, background where it certainly does not. Why that side: a band
// of the max norm of side s is s (|cos θ| + |sin θ|) thick across a line at angle θ, 4 s / π on
// average, so the line is `width` pixels thick on average. surf's draw_curve
// (core/surf_script.h), for Singular's plot() of a curve.
//
// How a square is decided: f at its centre c, and a bound on f's change over it (Taylor's, to
// second order: plane_curve.cpp's change): where |f(c)| beats that bound plus the evaluation's
// rounding, no point of the square is on the curve. Where f has certain,
// opposite signs at two of its corners (or its centre), the curve crosses it (f is continuous).
// Else the square is split in four, down to kCurveDepth levels; what is still open then is
// undecided (drawn as ink, where the curve passes within its bound, and counted: a touching
// point, an isolated real point, or a curve thinner than the rounding).
#pragma once

#include "core/expr/ast.h"

#include <cstdint>
#include <vector>

namespace sc {

inline constexpr int kCurveDepth = 5;

// Pixel (p, q)'s centre is (x0 + (p + 0.5) unit, y0 − (q + 0.5) unit): row 0 at the top.
struct PlaneView {
  double x0 = -10.0, y0 = 10.0, unit = 0.04;
};

struct CurveRaster {
  std::vector<std::uint8_t> ink; // width x height, row 0 at the top: 1 ink, 0 background
  long long undecided = 0;       // pixels drawn as ink without a certain crossing
};

// f: a folded tree (expr::bindFormula) in x and y; throws std::invalid_argument where it holds z
// or does not expand (expr::expandDegree's budget).
CurveRaster rasterizePlaneCurve(const expr::Tree& folded, const PlaneView& view, int width, int height,
                                double curveWidth);

} // namespace sc
