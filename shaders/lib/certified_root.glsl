// The certified first root in the working precision (float, or double where the GL's fp64 is
// as fast as float: GpuRenderer::usesDouble): GPU twin of src/core/certified_root.h (same steps, same
// bound updates; see that header and shaders/README.md "Certified float" for the bound).
// Every decision is checked against E, a bound on |ĉ_k − c_k| for the coefficients held:
// a sign is certain where |c_k| > E; a part is excluded only when all its coefficients have
// one certain sign; a hit is certain only when its bracket has certain, opposite end signs,
// everything before it was excluded, and its position is pinned to within δ. Otherwise the
// pixel is marked uncertain and redone in higher precision (GpuRenderer::repair).
// Needs lib/bernstein.glsl and lib/root_finder.glsl (signOf, firstPolygonZero, newtonBisection).

// u: the working precision's unit roundoff. The bounds themselves are floats in either
// precision (E is far above float's smallest normal, 1.2e-38, wherever it decides anything);
// kBoundRounding covers the float rounding of the bound's own arithmetic (at most three
// operations of relative 2^-24 each, rounded up), which 2 d u no longer covers in double.
#if REAL_IS_DOUBLE
const float kUnit = 1.0 / 9007199254740992.0; // 2^-53
#else
const float kUnit = 1.0 / 16777216.0; // 2^-24
#endif
const float kBoundRounding = 1.0 + 1.0 / 2097152.0; // 1 + 2^-21

// E after one de Casteljau split of coefficients bounded by maxAbs: the old errors pass
// through d convex levels (relative 2 d u), and each level adds at most 4 u max|c|.
float splitBound(float e, float maxAbsC) {
  const float d = float(MAX_DEGREE);
  return (e * (1.0 + 2.0 * d * kUnit) + 4.0 * d * kUnit * maxAbsC) * kBoundRounding;
}

float maxAbsOf(REAL c[MAX_COEFFS]) {
  float m = 0.0;
  for (int k = 0; k <= MAX_DEGREE; ++k) m = max(m, abs(float(c[k])));
  return m;
}

bool allSignsCertain(REAL c[MAX_COEFFS], float bound) {
  bool all = true;
  for (int k = 0; k <= MAX_DEGREE; ++k) all = all && abs(c[k]) > REAL(bound);
  return all;
}

// Whether the first root lies within δ of w, checked on base (r on [a, b]) when every part
// before lo is excluded and w - δ <= lo: then [w - δ, lo) holds no root, and certain, opposite
// signs of r at w - δ and w + δ put a root between them. Where the subdivision converges onto
// a root, one end of its interval sits on the root and has no certain sign: this is what
// certifies those rays (most hits).
bool pinnedByBase(REAL base[MAX_COEFFS], float baseBound, REAL a, REAL b, REAL lo, REAL w, REAL delta) {
  if (w - delta > lo) return false;
  const int d = MAX_DEGREE;
  float evalBound = (baseBound * (1.0 + 2.0 * float(d) * kUnit) + 6.0 * float(d) * kUnit * maxAbsOf(base)) * kBoundRounding;
  REAL l = (w - delta - a) / (b - a), r = (w + delta - a) / (b - a);
  int sl = l <= REAL(0.0) ? signOf(base[0], baseBound) : signOf(evaluateBernstein(base, l), evalBound);
  int sr = r >= REAL(1.0) ? signOf(base[d], baseBound) : signOf(evaluateBernstein(base, r), evalBound);
  return sl * sr < 0;
}

// Returns the root in w, or -1; `certain` says whether the answer (root or none) is certain.
// next: where the search for the following root may start (composite.frag): the end of the
// bracket or isolating interval that holds this root, or w + δ where the root was pinned by
// certain signs at w ± δ (CPU twin: CertifiedRoot::next).
REAL certifiedFirstRootNext(REAL original[MAX_COEFFS], REAL a, REAL b, float bound, REAL tolerance, REAL delta,
                            int maxSteps, out bool certain, out REAL next) {
  next = b;
  const int d = MAX_DEGREE;
  certain = true;
  if (!(a < b)) return REAL(-1.0);
  if (!(bound < 1e37)) { certain = false; return REAL(-1.0); } // overflow or NaN
  if (firstPolygonZero(original, bound) < REAL(0.0)) return REAL(-1.0);
  REAL base[MAX_COEFFS] = original;
  REAL scratch[MAX_COEFFS];
  float baseBound = bound;
  if (b < REAL(1.0)) {
    baseBound = splitBound(baseBound, maxAbsOf(base));
    deCasteljauSplit(base, b, base, scratch);
  }
  if (a > REAL(0.0)) {
    baseBound = splitBound(baseBound, maxAbsOf(base));
    deCasteljauSplit(base, a / b, scratch, base);
  }
  REAL c[MAX_COEFFS] = base;
  REAL left[MAX_COEFFS];
  REAL right[MAX_COEFFS];
  float e = baseBound;
  REAL lo = a, hi = b, t = REAL(-1.0);
  bool isolated = false;
  for (int step = 0; step < maxSteps; ++step) {
    t = firstPolygonZero(c, e);
    bool restart = t < REAL(0.0);
    if (restart && hi >= b) return REAL(-1.0); // all of [a, b] excluded for certain
    REAL width = hi - lo;
    if (!restart) {
      if (t == REAL(0.0)) { // r(lo)'s sign is uncertain: a root at lo?
        certain = pinnedByBase(base, baseBound, a, b, lo, lo, delta);
        next = lo + delta;
        return lo;
      }
      bool bracket = signOf(c[0], e) * signOf(c[d], e) < 0;
      if (width <= tolerance) {
        REAL w = lo + t * width;
        certain = bracket || pinnedByBase(base, baseBound, a, b, lo, w, delta);
        next = bracket ? hi : max(hi, w + delta);
        return w;
      }
      if (bracket && signChanges(c, e) == 1) { isolated = true; break; }
    }
    // One split per step, of base (restart on [hi, b]) or of c at its polygon's zero.
    REAL source[MAX_COEFFS];
    for (int k = 0; k < MAX_COEFFS; ++k) source[k] = restart ? base[k] : c[k];
    float sourceBound = restart ? baseBound : e;
    REAL split = restart ? (hi - a) / (b - a) : clamp(t, REAL(1.0 / 64.0), REAL(63.0 / 64.0));
    float newBound = splitBound(sourceBound, maxAbsOf(source));
    deCasteljauSplit(source, split, left, right);
    REAL mid = restart ? hi : lo + split * width;
    int s0 = signOf(left[0], newBound);
    bool leftExcluded = !restart && s0 != 0;
    for (int k = 1; k <= d; ++k) leftExcluded = leftExcluded && signOf(left[k], newBound) == s0;
    e = newBound;
    if (restart) {
      c = right;
      lo = hi;
      hi = b;
    } else if (!leftExcluded) {
      c = left;
      hi = mid;
    } else {
      c = right;
      lo = mid;
    }
  }
  next = hi;
  if (!isolated) { // out of steps
    certain = false;
    t = firstPolygonZero(c, e);
    return t >= REAL(0.0) ? lo + t * (hi - lo) : REAL(-1.0);
  }
  REAL width = hi - lo;
  REAL local = newtonBisection(c, t, tolerance / width);
  REAL w = lo + local * width;
  if (width <= 2.0 * delta) return w;
  // The only root of [lo, hi] (all signs certain, one change) lies within δ of w if r has
  // c_0's sign at w - δ and c_d's at w + δ, for certain. Volk–Schumaker evaluation: its
  // rounding is within (5d + 4) u max|c| (3d + 2 operations per term, C(d,k) built up by 2d
  // products); 6 d u leaves a margin.
  if (!allSignsCertain(c, e)) {
    certain = pinnedByBase(base, baseBound, a, b, lo, w, delta);
    next = w + delta; // [lo, hi] may hold more roots: only w ± δ has certain signs
    return w;
  }
  float evalBound = (e * (1.0 + 2.0 * float(d) * kUnit) + 6.0 * float(d) * kUnit * maxAbsOf(c)) * kBoundRounding;
  int s0 = signOf(c[0], e);
  REAL l = local - delta / width, r = local + delta / width;
  bool leftOk = l <= REAL(0.0) || signOf(evaluateBernstein(c, l), evalBound) == s0;
  bool rightOk = r >= REAL(1.0) || signOf(evaluateBernstein(c, r), evalBound) == -s0;
  certain = leftOk && rightOk;
  if (!certain) {
    certain = pinnedByBase(base, baseBound, a, b, lo, w, delta);
    next = w + delta;
  }
  return w;
}

REAL certifiedFirstRoot(REAL original[MAX_COEFFS], REAL a, REAL b, float bound, REAL tolerance, REAL delta,
                        int maxSteps, out bool certain) {
  REAL next;
  return certifiedFirstRootNext(original, a, b, bound, tolerance, delta, maxSteps, certain, next);
}
