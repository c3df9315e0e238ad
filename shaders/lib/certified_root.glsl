// The certified first root in the working precision (float, or double where the GL's fp64 is
// as fast as float: CertifiedFramePlan::usesDouble): GPU twin of src/core/certified_root.h with its
// LocalBound (same steps, same bound updates; see that header and shaders/README.md
// "Certified float" for the bound). Every decision is checked against E_k, a bound on
// |ĉ_k − c_k| for each coefficient held: a sign is certain where |c_k| > E_k; a part is
// excluded only when all its coefficients have one certain sign; a hit is certain only when
// its bracket has certain, opposite end signs, everything before it was excluded, and its
// position is pinned to within δ. Otherwise the pixel is marked uncertain and redone in higher
// precision (GpuRenderer::repair).
// Why one bound per coefficient: a ray's coefficients span decades (toward the frustum's far
// end f grows like depth^d), and one bound for all, max|c|'s rounding, swamped the small
// coefficients near the surface that decide the root (shaders/README.md, "Certified float").
// Needs lib/bernstein.glsl and lib/root_finder.glsl (signOf, signChanges, firstPolygonZero,
// newtonBisection).
//
// LOCAL_BOUNDS (CertifiedFramePlan::localBounds): 1 in float (every degree), one bound per coefficient
// (BOUND(e) is an array, AT(e, k) its entry k); else one bound for all (a scalar), the CPU
// renderer's UniformBound. Why not in double: almost no ray is uncertain there either way, and
// the second split per step would cost every ray. (Float at degrees 38-40 had one for all too,
// until the bands' halves came from G in double-double: CertifiedFramePlan::kLocalBoundsMaxDegree.)
// Every loop over the arrays is in pieces of at most
// UNROLL steps (lib/precision.glsl): rolled, llvmpipe took minutes to compile the program.

// u: the working precision's unit roundoff. The bounds are floats in either precision (E is
// far above float's smallest normal, 1.2e-38, wherever it decides anything; boundContract
// keeps it at least 1e-30), so each update is rounded up for float's own arithmetic:
// kBoundRounding (1 + 2^-21) covers the few operations of an update, 1 + (2d + 8) 2^-24 the d
// levels of a split of a non-negative array, 1 + (3d + 8) 2^-24 a Volk–Schumaker evaluation of
// one (3d + 2 operations a term).
#if REAL_IS_DOUBLE
const float kUnit = 1.0 / 9007199254740992.0; // 2^-53
#else
const float kUnit = 1.0 / 16777216.0; // 2^-24
#endif
const float kBoundUnit = 1.0 / 16777216.0; // 2^-24: the bounds' arithmetic
const float kBoundRounding = 1.0 + 8.0 * kBoundUnit;

#if LOCAL_BOUNDS
// (1 + 2 d u) E + r d u |c|: what a split (r = 4: each level's s a + t b) or an evaluation
// (r = 6) carries to its results, before the convex weights (core/certified_root.h); here with
// the rounding factors of the update (kBoundRounding) and of the split or evaluation that
// follows folded in. Both are linear and positive in the carried array, so scaling it first
// bounds as scaling their results does, for one multiply-add a coefficient and no pass over
// both parts of a split. Each factor is at least the product it stands
// for (1 + (4d + 16) 2^-24 and 1 + (5d + 16) 2^-24, with terms in 2^-48 that the margin
// covers); the compiler folds those of |c| in float, within 2^-25 of them, inside the margin.
const float kCarrySplitE = 1.0 + float(4 * MAX_DEGREE + 20) * kBoundUnit;
const float kCarrySplitC = 4.0 * float(MAX_DEGREE) * kUnit * (1.0 + float(2 * MAX_DEGREE + 20) * kBoundUnit);
const float kCarryEvalE = 1.0 + float(6 * MAX_DEGREE + 20) * kBoundUnit;
const float kCarryEvalC = 6.0 * float(MAX_DEGREE) * kUnit * (1.0 + float(4 * MAX_DEGREE + 20) * kBoundUnit);

void carried(REAL c[MAX_COEFFS], BOUND(e), float factorE, float factorC, out float f[MAX_COEFFS]) {
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) f[k] = e[k] * factorE + abs(float(c[k])) * factorC;
  for (int k = UNROLL; k < MAX_COEFFS; ++k) f[k] = e[k] * factorE + abs(float(c[k])) * factorC;
}

// The bounds of the parts of c split at t: E'_k = split((1 + 2du) E + 4du |c|)_k. (LOCAL_BOUNDS
// is float only: REAL is float here, and deCasteljauSplit takes the float arrays.)
void splitBounds(REAL c[MAX_COEFFS], BOUND(e), REAL t, out BOUND(left), out BOUND(right)) {
  float f[MAX_COEFFS];
  carried(c, e, kCarrySplitE, kCarrySplitC, f);
  deCasteljauSplit(f, t, left, right);
}

// The bound on r(t) from evaluateBernstein (Volk–Schumaker: within (5d + 4) u Σ |c_k| B_k(t)
// of the exact value of the ĉ it is given; 6 d u leaves a margin): Σ B_k(t) ((1 + 2du) E_k + 6du |c_k|).
float evaluationBound(REAL c[MAX_COEFFS], BOUND(e), REAL t) {
  float f[MAX_COEFFS];
  carried(c, e, kCarryEvalE, kCarryEvalC, f);
  return evaluateBernstein(f, t);
}

bool boundFinite(BOUND(e)) {
  bool finite = true;
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k) finite = finite && e[k] < 1e37;
  for (int k = UNROLL; k <= MAX_DEGREE; ++k) finite = finite && e[k] < 1e37;
  return finite;
}
#else
float maxAbsOf(REAL c[MAX_COEFFS]) {
  float m = 0.0;
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k) m = max(m, abs(float(c[k])));
  for (int k = UNROLL; k <= MAX_DEGREE; ++k) m = max(m, abs(float(c[k])));
  return m;
}

// One bound for all: E' = E (1 + 2du) + 4du max|c| for both parts.
void splitBounds(REAL c[MAX_COEFFS], BOUND(e), REAL t, out BOUND(left), out BOUND(right)) {
  const float d = float(MAX_DEGREE);
  left = (e * (1.0 + 2.0 * d * kUnit) + 4.0 * d * kUnit * maxAbsOf(c)) * kBoundRounding;
  right = left;
}

// Volk–Schumaker evaluation: E (1 + 2du) + 6du max|c|.
float evaluationBound(REAL c[MAX_COEFFS], BOUND(e), REAL t) {
  const float d = float(MAX_DEGREE);
  return (e * (1.0 + 2.0 * d * kUnit) + 6.0 * d * kUnit * maxAbsOf(c)) * kBoundRounding;
}

bool boundFinite(BOUND(e)) { return e < 1e37; }
#endif

bool allSignsCertain(REAL c[MAX_COEFFS], BOUND(e)) {
  bool all = true;
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k) all = all && abs(c[k]) > REAL(AT(e, k));
  for (int k = UNROLL; k <= MAX_DEGREE; ++k) all = all && abs(c[k]) > REAL(AT(e, k));
  return all;
}

#if LOCAL_BOUNDS
// Whether c, a bracket, holds exactly one root for any exact coefficients within the bounds
// (core/certified_root.h's isolatedBySigns: c_0, c_d of certain, opposite signs and at most one
// sign change over every choice of the uncertain ones, Descartes' rule for Bernstein
// coefficients), also where the coefficient next to the change is within its bound of zero, as
// it is near most roots. The pattern: t_k = s_k s_0 non-increasing with at most one 0 (s_k the
// certain sign, 0 where uncertain). Written so rather than as the two-state walk over the
// signs (mostSignChanges), which runs more instructions.
// In masks rather than integer signs: with c_0's sign flipped to +, "same" is t_k = 1, "opposite"
// t_k = -1, neither t_k = 0; t non-increasing is no "same" after a "not same" and nothing but
// "opposite" after one, and (the 0s being then contiguous) at most one 0 is no two in a row.
// llvmpipe's code for the integer form multiplied and packed every sign; the masks run fewer
// instructions and make a smaller program (the instruction cache: shaders/README.md).
// One step of isolatedBySigns: v = c_k times c_0's sign, ek its bound.
void isolationStep(REAL v, float ek, inout bool isolated, inout bool sawNotSame, inout bool sawOpposite,
                   inout bool lastZero) {
  bool same = v > REAL(ek), opposite = v < -REAL(ek);
  bool zero = !same && !opposite;
  isolated = isolated && !(sawNotSame && same) && !(sawOpposite && !opposite) && !(lastZero && zero);
  sawNotSame = sawNotSame || !same;
  sawOpposite = sawOpposite || opposite;
  lastZero = zero;
}

bool isolatedBySigns(REAL c[MAX_COEFFS], BOUND(e)) {
  REAL flip = c[0] > REAL(0.0) ? REAL(1.0) : REAL(-1.0); // exact
  bool isolated = c[0] * flip > REAL(e[0]) && c[MAX_DEGREE] * flip < -REAL(e[MAX_DEGREE]);
  bool sawNotSame = false, sawOpposite = false, lastZero = false;
  for (int k = 1; k <= min(MAX_DEGREE, UNROLL - 1); ++k)
    isolationStep(c[k] * flip, e[k], isolated, sawNotSame, sawOpposite, lastZero);
  for (int k = UNROLL; k <= MAX_DEGREE; ++k)
    isolationStep(c[k] * flip, e[k], isolated, sawNotSame, sawOpposite, lastZero);
  return isolated;
}

// root_finder.glsl's firstPolygonZero with a threshold per coefficient (GLSL has no generic
// functions, and an array of one threshold would cost the plain finder's arrays registers): the
// position in [0, 1] of the control polygon's first zero over certain signs, -1 when every sign
// is c_0's, certain, 0 when c_0's is not.
// Walked from the top with plain selects, so that the last write is the first k where the
// polygon leaves c_0's certain sign, and in masks as isolatedBySigns.
// One step k of certainPolygonZero's walk from the top (e1: c_{k+1}'s bound).
void certainLeaves(int k, REAL flip, REAL ck, REAL ck1, float e1, inout int found, inout bool onZero, inout REAL here,
                   inout REAL next) {
  bool leaves = !(ck1 * flip > REAL(e1));
  found = leaves ? k : found;
  onZero = leaves ? !(abs(ck1) > REAL(e1)) : onZero;
  here = leaves ? ck : here;
  next = leaves ? ck1 : next;
}

REAL certainPolygonZero(REAL c[MAX_COEFFS], BOUND(e)) {
  const int d = MAX_DEGREE;
  if (!(abs(c[0]) > REAL(e[0]))) return REAL(0.0);
  REAL flip = c[0] > REAL(0.0) ? REAL(1.0) : REAL(-1.0);
  int found = -1;
  bool onZero = false;
  REAL here = REAL(0.0), next = REAL(0.0);
  for (int k = d - 1; k >= UNROLL; --k) certainLeaves(k, flip, c[k], c[k + 1], e[k + 1], found, onZero, here, next);
  for (int k = min(d - 1, UNROLL - 1); k >= 0; --k)
    certainLeaves(k, flip, c[k], c[k + 1], e[k + 1], found, onZero, here, next);
  if (found < 0) return REAL(-1.0);
  return onZero ? REAL(found + 1) / REAL(d) : (REAL(found) + here / (here - next)) / REAL(d);
}
#else
int certainSignChanges(REAL c[MAX_COEFFS], BOUND(e)) { return signChanges(c, REAL(e)); }
REAL certainPolygonZero(REAL c[MAX_COEFFS], BOUND(e)) { return firstPolygonZero(c, REAL(e)); }
#endif

// base: r on [a, b] and its bounds, by a split at b (the left part) then at a / b (the right
// part), as core/certified_root.h does. One loop over the splits a ray needs, not one copy of
// the code per split: its trip count is the ray's, so Mesa does not unroll it, and the program
// stays smaller, toward the 32 KB instruction cache llvmpipe's code misses.
void restrictWithBound(REAL original[MAX_COEFFS], BOUND(bound), REAL a, REAL b, out REAL base[MAX_COEFFS],
                       out BOUND(baseBound)) {
  base = original;
  baseBound = bound;
  REAL left[MAX_COEFFS];
  REAL right[MAX_COEFFS];
  BOUND(leftBound);
  BOUND(rightBound);
  for (int i = b < REAL(1.0) ? 0 : 1; i < (a > REAL(0.0) ? 2 : 1); ++i) {
    REAL at = i == 0 ? b : a / b;
    splitBounds(base, baseBound, at, leftBound, rightBound);
    deCasteljauSplit(base, at, left, right);
    for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) base[k] = i == 0 ? left[k] : right[k];
    for (int k = UNROLL; k < MAX_COEFFS; ++k) base[k] = i == 0 ? left[k] : right[k];
    CHOOSE_BOUND(baseBound, i == 0, leftBound, rightBound);
  }
}

// One step of the subdivision: one split, of base (restart: on to [hi, b]) or of c at its
// polygon's zero t, and of its bounds; c, e and [lo, hi] become the part kept. Excluded: a left
// part whose coefficients all have one certain sign. The part kept is chosen by selects, not by
// assignments in branches: llvmpipe blends every assignment under a branch's mask.
void subdivisionStep(REAL base[MAX_COEFFS], BOUND(baseBound), REAL a, REAL b, bool restart, REAL t,
                     inout REAL c[MAX_COEFFS], inout BOUND(e), inout REAL lo, inout REAL hi) {
  const int d = MAX_DEGREE;
  REAL source[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) source[k] = restart ? base[k] : c[k];
  for (int k = UNROLL; k < MAX_COEFFS; ++k) source[k] = restart ? base[k] : c[k];
  BOUND(sourceBound);
  CHOOSE_BOUND(sourceBound, restart, baseBound, e);
  REAL split = restart ? (hi - a) / (b - a) : clamp(t, REAL(1.0 / 64.0), REAL(63.0 / 64.0));
  REAL left[MAX_COEFFS];
  REAL right[MAX_COEFFS];
  BOUND(leftBound);
  BOUND(rightBound);
  splitBounds(source, sourceBound, split, leftBound, rightBound);
  deCasteljauSplit(source, split, left, right);
  REAL mid = restart ? hi : lo + split * (hi - lo);
  bool allPositive = true, allNegative = true;
  for (int k = 0; k <= min(d, UNROLL - 1); ++k) {
    allPositive = allPositive && left[k] > REAL(AT(leftBound, k));
    allNegative = allNegative && left[k] < -REAL(AT(leftBound, k));
  }
  for (int k = UNROLL; k <= d; ++k) {
    allPositive = allPositive && left[k] > REAL(AT(leftBound, k));
    allNegative = allNegative && left[k] < -REAL(AT(leftBound, k));
  }
  bool keepLeft = !restart && !(allPositive || allNegative);
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) c[k] = keepLeft ? left[k] : right[k];
  for (int k = UNROLL; k < MAX_COEFFS; ++k) c[k] = keepLeft ? left[k] : right[k];
  CHOOSE_BOUND(e, keepLeft, leftBound, rightBound);
  REAL newLo = restart ? hi : keepLeft ? lo : mid;
  hi = restart ? b : keepLeft ? mid : hi;
  lo = newLo;
}

// A pinned root's check: where every part before pinLo is excluded and w - δ <= pinLo,
// [w - δ, pinLo) holds no root, and certain, opposite signs of r at w - δ and w + δ put one
// between them (base's, on [a, b]). An isolated root (onC: the only one of c's [lo, hi]) needs
// c's signs at w ± isolatedDelta, c_0's on the left and c_d's on the right. Where the
// subdivision converges onto a root, one end of its interval sits on the root and has no certain
// sign: this certifies those rays (most hits). One evaluation of r and its bound at each side,
// of c or of base, written once: llvmpipe runs every branch for the whole group of 8 pixels, and
// it paid for two such checks in code, in a program that outgrew the 32 KB instruction cache.
bool pinCertain(REAL c[MAX_COEFFS], BOUND(e), REAL base[MAX_COEFFS], BOUND(baseBound), REAL a, REAL b, REAL lo,
                REAL hi, bool onC, REAL pinW, REAL pinLo, REAL delta, REAL isolatedDelta, out REAL within) {
  const int d = MAX_DEGREE;
  REAL x0 = onC ? lo : a, x1 = onC ? hi : b;
  REAL poly[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) poly[k] = onC ? c[k] : base[k];
  for (int k = UNROLL; k < MAX_COEFFS; ++k) poly[k] = onC ? c[k] : base[k];
  BOUND(polyBound);
  CHOOSE_BOUND(polyBound, onC, e, baseBound);
  REAL width = onC ? isolatedDelta : delta;
  within = width;
  REAL l = (pinW - width - x0) / (x1 - x0), r = (pinW + width - x0) / (x1 - x0);
  int sl = l <= REAL(0.0) ? signOf(poly[0], REAL(AT(polyBound, 0)))
                          : signOf(evaluateBernstein(poly, l), REAL(evaluationBound(poly, polyBound, l)));
  int sr = r >= REAL(1.0) ? signOf(poly[d], REAL(AT(polyBound, d)))
                          : signOf(evaluateBernstein(poly, r), REAL(evaluationBound(poly, polyBound, r)));
  int s0 = signOf(c[0], REAL(AT(e, 0)));
  return onC ? sl == s0 && sr == -s0 : pinW - delta <= pinLo && sl * sr < 0;
}

// Returns the root in w, or -1; `certain` says whether the answer (root or none) is certain.
// next: where the search for the following root may start (composite.frag): the end of the
// bracket or isolating interval that holds this root, or w + δ where the root was pinned by
// certain signs at w ± δ (CPU twin: CertifiedRoot::next).
// isolatedDelta: the width an isolated root (the only one of its interval, for certain) is
// pinned to; a pinned root that is not isolated keeps δ, which says that no other sheet lies
// nearer (CPU twin: CertifiedOptions::isolatedPositionWidth). within: how far the root returned
// may be from the true one (its bracket's width, δ, or isolatedDelta).
// The steps: base = r on [a, b] (restrictWithBound); subdivision (subdivisionStep) until the
// interval is excluded, narrower than the tolerance, isolated or pinned at an uncertain end; an
// isolated root's Newton iterate, certain where its interval is narrower than 2 isolatedDelta.
// Else the root's position is checked by signs (pinCertain), after the loop, not in it:
// llvmpipe runs the body of an `if` for the whole group of 8 pixels, whatever the mask, so
// checks written in the loop cost every pixel four evaluations (and their bounds) a step. The
// only root of an isolated [lo, hi] (LOCAL_BOUNDS: at most one change for any exact c; else all
// signs certain, one change) lies within δ of w if r has c_0's sign at w - δ and c_d's at
// w + δ, for certain; without LOCAL_BOUNDS and with an uncertain sign, [lo, hi] may hold more
// roots: then base's signs at w ± δ, with [a, lo) excluded, as for a pinned root.
REAL certifiedFirstRootWidths(REAL original[MAX_COEFFS], REAL a, REAL b, BOUND(bound), REAL tolerance, REAL delta,
                              REAL isolatedDelta, int maxSteps, out bool certain, out REAL next, out REAL within) {
  next = b;
  within = delta;
  const int d = MAX_DEGREE;
  certain = true;
  if (!(a < b)) return REAL(-1.0);
  if (!boundFinite(bound)) { certain = false; return REAL(-1.0); } // overflow or NaN
  if (certainPolygonZero(original, bound) < REAL(0.0)) return REAL(-1.0);
  REAL base[MAX_COEFFS];
  BOUND(baseBound);
  restrictWithBound(original, bound, a, b, base, baseBound);
  REAL c[MAX_COEFFS] = base;
  BOUND(e) = baseBound;
  REAL lo = a, hi = b, t = REAL(-1.0);
  bool isolated = false, pin = false; // pin: a root whose certainty pinCertain checks after the loop
  REAL pinLo = a, pinW = a, pinNext = b;
  for (int step = 0; step < maxSteps; ++step) {
    t = certainPolygonZero(c, e);
    bool restart = t < REAL(0.0);
    if (restart && hi >= b) return REAL(-1.0); // all of [a, b] excluded for certain
    REAL width = hi - lo;
    if (!restart) {
      if (t == REAL(0.0)) { // r(lo)'s sign is uncertain: a root at lo?
        pin = true;
        pinLo = lo;
        pinW = lo;
        pinNext = lo + delta;
        break;
      }
      bool bracket = signOf(c[0], REAL(AT(e, 0))) * signOf(c[d], AT(e, d)) < 0;
      if (width <= tolerance) {
        REAL w = lo + t * width;
        if (bracket) {
          next = hi;
          within = width;
          return w;
        }
        pin = true;
        pinLo = lo;
        pinW = w;
        pinNext = max(hi, w + delta);
        break;
      }
#if LOCAL_BOUNDS
      if (isolatedBySigns(c, e)) { isolated = true; break; } // a bracket, one change at most
#else
      if (bracket && certainSignChanges(c, e) == 1) { isolated = true; break; }
#endif
    }
    subdivisionStep(base, baseBound, a, b, restart, t, c, e, lo, hi);
  }
  if (!pin && !isolated) { // out of steps
    next = hi;
    certain = false;
    t = certainPolygonZero(c, e);
    return t >= REAL(0.0) ? lo + t * (hi - lo) : REAL(-1.0);
  }
  bool onC = false; // the check evaluates c on [lo, hi] (isolated), else base on [a, b]
  if (!pin) {
    REAL w = lo + newtonBisection(c, t, tolerance / (hi - lo)) * (hi - lo);
    if (hi - lo <= 2.0 * isolatedDelta) {
      next = hi;
      within = hi - lo;
      return w;
    }
#if LOCAL_BOUNDS
    onC = true;
#else
    onC = allSignsCertain(c, e);
#endif
    pinLo = lo;
    pinW = w;
    pinNext = onC ? hi : w + delta;
  }
  certain = pinCertain(c, e, base, baseBound, a, b, lo, hi, onC, pinW, pinLo, delta, isolatedDelta, within);
  next = pinNext;
  return pinW;
}

REAL certifiedFirstRootNext(REAL original[MAX_COEFFS], REAL a, REAL b, BOUND(bound), REAL tolerance, REAL delta,
                            int maxSteps, out bool certain, out REAL next) {
  REAL within;
  return certifiedFirstRootWidths(original, a, b, bound, tolerance, delta, delta, maxSteps, certain, next, within);
}

REAL certifiedFirstRoot(REAL original[MAX_COEFFS], REAL a, REAL b, BOUND(bound), REAL tolerance, REAL delta,
                        int maxSteps, out bool certain) {
  REAL next, within;
  return certifiedFirstRootWidths(original, a, b, bound, tolerance, delta, delta, maxSteps, certain, next, within);
}
