// Deep bands (core/column_bands.h, BandDepthSearch): the search for a band's surface in w, the
// restrictions in double-double and the derivative in v that a deep band's windows take. What
// each does and its bound is with it; shaders/README.md, "Deep bands", puts them together.
#pragma once

#include "core/double_double.h"
#include "core/frustum.h"

#include <cstddef>
#include <vector>

namespace sc {

// Below this window-relative piece width a band's halves follow
// its surface. At the gallery's default views a band's piece is 1/16-1/64 of its window, and the
// halves stay the middle split's; from about 10x zoom onto a point they follow the surface.
inline constexpr double kDeepPiece = 1.0 / 128.0;

// The run spans at most this many pieces from its first (the left half's end): within it the
// first roots of a band's rays are one cluster (a cone's two sheets at a node, with the pieces
// between them that hold no root of any ray of the band); past it they are not, and the search
// would cost more than the rays. With 32, at 10^7 the cluster outgrew the run (the first roots
// just past it, in the right half at the far end's scale), and a quarter of the rays went to the
// CPU.
inline constexpr int kRunPieces = 128;
// The double search's run where the search again in double-double follows a full one
// (bandsOfColumns): past its first 32 pieces that search costs no more than the double one's
// run, and decides more of the rays it holds (docs/benchmarks.md, "Behind the code").
inline constexpr int kDoubleRunPieces = 32;

// The first run [a, b] of [0, 1] (x's own w) where x, a band's T on its window (index k at stride
// `lanes`, lanes j < n), may vanish: bisection from the left, each piece by one split at 1/2 of
// its parent (exact parameters, so the pieces are the dyadic intervals they are named), dropped
// where every coefficient has one sign beyond e0 + de depth (the rounding grows by 3d 2^-53 S a
// split), kept at `piece` wide; a from the first piece kept, b the end of the last kept within
// runPieces pieces of a (past a, a piece that ends before the run's end is kept whole, not
// halved down to `piece`). found false: every piece dropped. `stack`: scratch.
struct FirstRun {
  bool found = false;
  double a = 0.0, b = 0.0;
  bool full = false; // the run's last piece is its runPieces-th: the cluster may go on past b
  bool closed = false; // found, and its runPieces pieces end within [0, 1]
};
FirstRun firstRun(const double* x, int n, int lanes, double e0, double de, double piece, std::vector<double>& stack,
                  int runPieces = kRunPieces);
// The same on T in double-double (a deep band's T from G in double-double; index k at stride
// `stride`, lanes j < n): zoomed in 10^7 onto a node, f near it is below the double search's e0
// for a micrometre of depth either side, and the run of kRunPieces ended before the surface
// (shaders/README.md, "Deep bands").
FirstRun firstRun(const DoubleDoubles& x, int n, int stride, double e0, double de, double piece,
                  std::vector<double>& stack);

// +1 where every value of the row hi[0 .. count) is above e, −1 where every one is below −e,
// else 0 (a NaN fails both). With low parts `lo` (else null), a double-double is compared as its
// double less (more) 2^-51 of it, more than its rounding.
int certainSign(const double* hi, const double* lo, int count, double e);
// Whether every coefficient of the bivariate (hi, lo) (index k at stride s, lanes j < n) has one
// sign beyond e: then no polynomial within e of it has a zero on its box (firstRun's test).
bool hasOneSign(const double* hi, const double* lo, int n, int s, double e);

// The windows past a deep band's run, from `from` (its end) to `to` (the band's w1), floats:
// `count` windows in order, each ending where the next begins. The first count − 2 cover the
// nearer half, their lengths growing by one factor g from `first` (the run's length), g at most
// 16 with as few of them as that takes (the rest empty), or all of them where those fall short;
// the last two are the farther half's halves. A window whose ends round to one float is empty
// (Interval{}), and the others close the gap. Why geometric near the run: over a window near
// the node, f grows from the node's scale by up to (its length / its distance from the node)^d,
// and a window about as long as its distance keeps that within float's reach. Why halves far
// from it: there the surface's own sheets decide, as in the default views, where a window of
// most of the depth leaves near-tangent rays undecided that its halves decide.
void windowsPast(float from, double first, float to, int count, Interval* out);

// restrictBernstein (core/column_bands.h) in double-double, the same splits (the left part at b,
// then the right part of that at fl(a / b)), each level (1 − t) x + t y as x + t (y − x) or
// y + (1 − t)(x − y), whichever weight is the smaller, with that weight exact: a level is within
// 2^-100 of the convex combination of |·| (3 2^-53 in double).
void restrictExtended(DoubleDoubles& x, int n, int s, int count, double a, double b);
// splitBernstein (core/column_bands.h) in double-double, each level as restrictExtended's: x
// becomes the part on [t, 1], `left` (the same layout and size) the part on [0, t].
void splitExtended(DoubleDoubles& x, DoubleDoubles& left, int n, int s, int count, double t);

// T = Σ_l m_l x_l and T' = Σ_l m'_l x_l (`slope`) from x in the bands' layout (l-major blocks
// of n `lanes`, index k at stride lanes, lanes j < n), in double-double, side by side: row k of
// out is T_k0 .. T_k(n−1), T'_k0 .. T'_k(n−1), a stride of 2n. Why together: the chain of
// splits that makes a deep band's windows splits both at the same parameters, and one call over
// rows of 2n costs less than two over rows of n. slope null: T alone, a stride of n (a band's
// halves in double-double, halvesInDoubleDouble in column_bands.h).
void contractExtended(const DoubleDoubles& x, const DoubleDouble* m, const DoubleDouble* slope, int n, int lanes,
                      DoubleDoubles& out);

// A deep band's T^v (∂g/∂v over the band, the global v, degree-raised back to d so that it takes
// the band's N as T does) from its window's T in double (index k at stride s, lanes j), into `to`
// (T's texel layout, kp texels a row); `length` the band's v1 − v0, `error` T's bound e S.
// Returns e^v, its bound on each coefficient (column_bands.cpp has the terms).
float derivativeInV(const std::vector<double>& x, int n, int s, double length, double error, float* to, int kp);

// A float at most x, and one ulp of float below it (more than a double's rounding of x); and
// the same above.
float floatBelow(double x);
float floatAbove(double x);

} // namespace sc
