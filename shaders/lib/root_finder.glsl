// The first root of a Bernstein polynomial in [a, b], GPU twin of src/core/root_finder.h
// (Mørken & Reimers: subdivide at the control polygon's first zero). Same steps:
//   one strict sign -> no root here: restart on the rest of the ray [hi, b];
//   one sign change with c_0, c_d of opposite sign -> isolated: safeguarded Newton;
//   else split at the polygon's first zero, keep the left part if it may hold a root.

int signOf(REAL v, REAL zero) { return v > zero ? 1 : (v < -zero ? -1 : 0); }

// Loops below run to a fixed end with no early exit or continue, so that with a fixed degree
// they unroll and index the coefficient arrays with constants only (see bernstein.glsl).
// One step of signChanges: s, the next coefficient's sign, against the last nonzero one.
void signStep(int s, inout int last, inout int changes) {
  changes += s != 0 && last != 0 && s != last ? 1 : 0;
  last = s != 0 ? s : last;
}

int signChanges(REAL c[MAX_COEFFS], REAL zero) {
  const int d = MAX_DEGREE;
  int changes = 0;
  int last = signOf(c[0], zero);
  for (int k = 1; k <= min(d, UNROLL - 1); ++k) signStep(signOf(c[k], zero), last, changes);
  for (int k = UNROLL; k <= d; ++k) signStep(signOf(c[k], zero), last, changes);
  return changes;
}

// One step k of firstPolygonZero's walk: the first k where the polygon leaves c_0's sign s0
// (s1: c_{k+1}'s), by selects.
void polygonLeaves(int k, int s0, int s1, REAL ck, REAL ck1, inout int found, inout bool onZero, inout REAL here,
                   inout REAL next) {
  bool first = found < 0 && s1 != s0;
  found = first ? k : found;
  onZero = first ? s1 == 0 : onZero;
  here = first ? ck : here;
  next = first ? ck1 : next;
}

// Position in [0,1] of the control polygon's first zero, or -1.
// (In one loop, rolled from degree 33, llvmpipe returned -1, no zero, for some rays whose
// polygon has one: lib/precision.glsl, UNROLL.)
REAL firstPolygonZero(REAL c[MAX_COEFFS], REAL zero) {
  const int d = MAX_DEGREE;
  int s0 = signOf(c[0], zero);
  if (s0 == 0) return REAL(0.0);
  int found = -1; // first k where the polygon leaves the sign of c_0
  bool onZero = false;
  REAL here = REAL(0.0), next = REAL(0.0);
  for (int k = 0; k < min(d, UNROLL); ++k)
    polygonLeaves(k, s0, signOf(c[k + 1], zero), c[k], c[k + 1], found, onZero, here, next);
  for (int k = UNROLL; k < d; ++k)
    polygonLeaves(k, s0, signOf(c[k + 1], zero), c[k], c[k + 1], found, onZero, here, next);
  if (found < 0) return REAL(-1.0);
  return onZero ? REAL(found + 1) / REAL(d) : (REAL(found) + here / (here - next)) / REAL(d);
}

REAL newtonBisection(REAL c[MAX_COEFFS], REAL t, REAL tol) {
  const int d = MAX_DEGREE;
  REAL lo = 0.0, hi = 1.0;
  bool increasing = c[d] > c[0];
  // The step limit of core/root_finder.h's newtonStepLimit: the halvings from 1 to tol, plus 4.
  int limit = 4 + int(ceil(log2(1.0 / float(tol))));
  for (int it = 0; it < limit && hi - lo > tol; ++it) {
    REAL f = evaluateBernstein(c, t);
    if (f == 0.0) return t;
    if ((f > 0.0) == increasing) hi = t; else lo = t;
    REAL df = evaluateBernsteinDerivative(c, t);
    REAL next = df != 0.0 ? t - f / df : REAL(-1.0);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (abs(next - t) < tol) return next;
    t = next;
  }
  return 0.5 * (lo + hi);
}

// Returns the root in w, or -1 when there is none in [a, b].
// The subdivision loop only isolates; Newton runs after it. On a SIMD rasterizer (llvmpipe runs
// 8-16 pixels in lock step) a Newton loop inside the subdivision loop is paid by every pixel of
// the group in every step where one of them reaches it.
REAL firstRoot(REAL original[MAX_COEFFS], REAL a, REAL b, REAL tolerance, REAL zeroRelative, int maxSteps) {
  const int d = MAX_DEGREE;
  if (!(a < b)) return REAL(-1.0);
  REAL scale = 0.0;
  for (int k = 0; k <= min(d, UNROLL - 1); ++k) scale = max(scale, abs(original[k]));
  for (int k = UNROLL; k <= d; ++k) scale = max(scale, abs(original[k]));
  if (scale == 0.0) return REAL(-1.0);
  REAL zero = zeroRelative * scale;
  // Convex hull on the whole ray first: one strict sign there means no root anywhere, without
  // paying for the restriction to [a, b].
  if (firstPolygonZero(original, zero) < REAL(0.0)) return REAL(-1.0);
  // base: r on [a, b]. A restart on the rest of the ray [hi, b] is one split of it.
  REAL base[MAX_COEFFS] = original;
  restrictBernstein(base, a, b);
  REAL c[MAX_COEFFS] = base;
  REAL left[MAX_COEFFS];
  REAL right[MAX_COEFFS];
  REAL lo = a, hi = b;
  REAL t = REAL(-1.0);
  bool isolated = false;
  for (int step = 0; step < maxSteps; ++step) {
    t = firstPolygonZero(c, zero);
    // No polygon zero: no root in [lo, hi], nor (invariant) anywhere in [a, hi); restart on
    // [hi, b], the right part of base split at hi.
    bool restart = t < REAL(0.0);
    if (restart && hi >= b) return REAL(-1.0);
    REAL width = hi - lo;
    if (!restart) {
      if (t == REAL(0.0) || width <= tolerance) return lo + t * width;
      if (signChanges(c, zero) == 1 && signOf(c[0], zero) * signOf(c[d], zero) < 0) {
        isolated = true;
        break;
      }
    }
    // One split per step, of base (restart) or of c at its polygon's zero: on a SIMD rasterizer
    // a split in each branch was two per step, as every pixel of a group runs both branches.
    REAL source[MAX_COEFFS];
    for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) source[k] = restart ? base[k] : c[k];
    for (int k = UNROLL; k < MAX_COEFFS; ++k) source[k] = restart ? base[k] : c[k];
    REAL split = restart ? (hi - a) / (b - a) : clamp(t, REAL(1.0 / 64.0), REAL(63.0 / 64.0));
    deCasteljauSplit(source, split, left, right);
    REAL mid = lo + split * width;
    int s0 = signOf(left[0], zero);
    bool leftMayHoldRoot = false;
    for (int k = 1; k <= min(d, UNROLL - 1); ++k) leftMayHoldRoot = leftMayHoldRoot || signOf(left[k], zero) != s0;
    for (int k = UNROLL; k <= d; ++k) leftMayHoldRoot = leftMayHoldRoot || signOf(left[k], zero) != s0;
    if (restart) {
      c = right;
      lo = hi;
      hi = b;
    } else if (leftMayHoldRoot) {
      c = left;
      hi = mid;
    } else {
      c = right;
      lo = mid;
    }
  }
  if (isolated) return lo + newtonBisection(c, t, tolerance / (hi - lo)) * (hi - lo);
  t = firstPolygonZero(c, zero);
  return t >= 0.0 ? lo + t * (hi - lo) : REAL(-1.0);
}
