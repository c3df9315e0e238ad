// A certified first-root oracle, trustworthy at every degree to 40: exact rational rays and
// exact real-root isolation on FLINT's integers.
//
// The ray of pixel (u, v) is the renderers' own line w -> L(u, v, w) (core/frustum.h), its two
// ends rounded to multiples of 2^-20 (so the ray polynomial's integers stay small; the ray moves
// by ~1e-6, far below a pixel and the tests' 1e-3 R). f(L(w)) is then a polynomial in w with
// rational coefficients, computed exactly from the folded formula tree (every literal a
// double, hence a rational). Its first root in the clip interval is isolated by
// Vincent–Collins–Akritas bisection: Descartes' rule of signs on exact integer transforms of
// the polynomial, which is exact where it counts 0 or 1 sign variations, down to 2^-40 of the
// interval. Nothing is rounded before the root is isolated, so the answer is the true first
// root of that ray, within ~1e-12 in w.
//
// A pixel is ambiguous, and left out of the error counts, where no finite precision can decide
// it the same way for the renderers' slightly different rays: the first root in the clip
// interval is a multiple root or a cluster narrower than 2^-40 (a tangent ray, or a ray through
// a singular point), or it lies within kClipMargin of the clip interval's ends (the GPU computes
// that interval in float).
#pragma once

#include "core/double_double.h"
#include "core/expr/ast.h"
#include "core/frustum.h"

#include <flint/fmpz_poly.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace sc::test {

struct ExactHit {
  bool ambiguous = false;
  bool hit = false;
  double w = -1.0; // the first root in the clip interval, in w
};

inline constexpr double kClipMargin = 1e-5; // in w

// Every crossing of a ray in its clip interval, in order (ExactOracle::traceAll). Ambiguous,
// besides the first root's rules: any multiple root or cluster, or two crossings closer than
// kCrossingSeparation in w, which no renderer with a position width δ (the GPU's 1e-4) can
// count the same way as the exact ray does.
struct ExactCrossings {
  bool ambiguous = false;
  std::vector<double> w;
};
inline constexpr double kCrossingSeparation = 1e-3;

// How the oracle takes a pixel's ray: its ends on the 2^-20 grid (small integers, fast; the ray
// moves by ~1e-6, below a pixel of a view wider than ~1e-3), or the exact doubles the frustum
// map gives (what a zoomed-in view needs: its pixels are 1e-10 wide and less).
enum class RayEnds { Grid, Exact };

class ExactOracle {
public:
  ExactOracle(const expr::Tree& folded, const FrustumMap& map, int width, int height, RayEnds ends = RayEnds::Grid);
  ExactHit trace(int p, int q) const;
  // The first `limit` crossings of pixel (p, q)'s ray.
  ExactCrossings traceAll(int p, int q, std::size_t limit) const;
  // trace and traceAll for every pixel, row by row (index q width + p), the rows shared out over
  // the cores (a ray costs up to ~5 ms at degree 40).
  std::vector<ExactHit> traceImage() const;
  std::vector<ExactCrossings> traceAllImage(std::size_t limit) const;
  // The crossings in [lo, hi] of Π (den_i w - num_i): the all-roots oracle's self-test.
  static ExactCrossings allRootsOfProduct(const std::vector<std::pair<long, long>>& roots, double lo, double hi,
                                          std::size_t limit);
  // Every real root of the Bernstein polynomial Σ c_k B_k(t) (degree c.size() − 1, the doubles
  // c_k exact) in [lo − kClipMargin, hi + kClipMargin], in order, each with whether it is a
  // multiple root or a cluster narrower than 2^-40 of the interval (one entry then). An
  // identically zero polynomial gives {lo, true}. For the certified finder's probe test.
  static std::vector<std::pair<double, bool>> bernsteinRoots(const std::vector<double>& c, double lo, double hi);
  // The first root in [lo, hi] of Π (den_i w - num_i) over the given (num_i, den_i), by the
  // same isolation: the oracle's self-test.
  static ExactHit firstRootOfProduct(const std::vector<std::pair<long, long>>& roots, double lo, double hi);
  // max_k |ĉ_k − c_k|, exactly up to its final rounding, where c are the degree-m Bernstein
  // coefficients (m = coefficients.size() − 1) on s ∈ [0, 1] of f(a + s (b − a)), a and b
  // the exact doubles: the check of core/ray_polynomial.h's bound. Infinite where f's
  // degree along the segment is above m.
  static double bernsteinDistance(const expr::Tree& folded, const glm::dvec3& a, const glm::dvec3& b,
                                  const std::vector<DoubleDouble>& coefficients);

private:
  static ExactCrossings allRootsOf(const fmpz_poly_struct* p, double lo, double hi, std::size_t limit);

  const expr::Tree& m_formula;
  const FrustumMap& m_map;
  int m_width, m_height;
  RayEnds m_ends;
};

} // namespace sc::test
