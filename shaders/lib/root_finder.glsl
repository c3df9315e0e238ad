// The first root of a Bernstein polynomial in [a, b], GPU twin of src/core/root_finder.h
// (Mørken & Reimers: subdivide at the control polygon's first zero). Same steps:
//   one strict sign -> no root here: restart on the rest of the ray [hi, b];
//   one sign change with c_0, c_d of opposite sign -> isolated: safeguarded Newton;
//   else split at the polygon's first zero, keep the left part if it may hold a root.

int signOf(REAL v, REAL zero) { return v > zero ? 1 : (v < -zero ? -1 : 0); }

int signChanges(REAL c[MAX_COEFFS], int d, REAL zero) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  int changes = 0;
  int last = signOf(c[0], zero);
  for (int k = 1; k <= d; ++k) {
    int s = signOf(c[k], zero);
    if (s == 0) continue;
    if (last != 0 && s != last) ++changes;
    last = s;
  }
  return changes;
}

// Position in [0,1] of the control polygon's first zero, or -1.
REAL firstPolygonZero(REAL c[MAX_COEFFS], int d, REAL zero) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  int s0 = signOf(c[0], zero);
  if (s0 == 0) return REAL(0.0);
  for (int k = 0; k < d; ++k) {
    int s1 = signOf(c[k + 1], zero);
    if (s1 == 0) return REAL(k + 1) / REAL(d);
    if (s1 != s0) return (REAL(k) + c[k] / (c[k] - c[k + 1])) / REAL(d);
  }
  return REAL(-1.0);
}

REAL newtonBisection(REAL c[MAX_COEFFS], int d, REAL t, REAL tol) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  REAL lo = 0.0, hi = 1.0;
  bool increasing = c[d] > c[0];
  for (int it = 0; it < 24 && hi - lo > tol; ++it) {
    REAL f = evaluateBernstein(c, d, t);
    if (f == 0.0) return t;
    if ((f > 0.0) == increasing) hi = t; else lo = t;
    REAL df = evaluateBernsteinDerivative(c, d, t);
    REAL next = df != 0.0 ? t - f / df : REAL(-1.0);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (abs(next - t) < tol) return next;
    t = next;
  }
  return 0.5 * (lo + hi);
}

// Returns the root in w, or -1 when there is none in [a, b].
REAL firstRoot(REAL original[MAX_COEFFS], int d, REAL a, REAL b, REAL tolerance, REAL zeroRelative, int maxSteps) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  if (!(a < b)) return REAL(-1.0);
  REAL scale = 0.0;
  for (int k = 0; k <= d; ++k) scale = max(scale, abs(original[k]));
  if (scale == 0.0) return REAL(-1.0);
  REAL zero = zeroRelative * scale;
  // Convex hull on the whole ray first: one strict sign there means no root anywhere, without
  // paying for the restriction to [a, b].
  if (firstPolygonZero(original, d, zero) < REAL(0.0)) return REAL(-1.0);
  REAL c[MAX_COEFFS] = original;
  restrictBernstein(c, d, a, b);
  REAL lo = a, hi = b;
  for (int step = 0; step < maxSteps; ++step) {
    REAL t = firstPolygonZero(c, d, zero);
    if (t < 0.0) {
      // No root in [lo, hi]: continue on the rest of the ray.
      if (hi >= b) return REAL(-1.0);
      lo = hi;
      hi = b;
      c = original;
      restrictBernstein(c, d, lo, hi);
      continue;
    }
    REAL width = hi - lo;
    if (t == 0.0 || width <= tolerance) return lo + t * width;
    if (signChanges(c, d, zero) == 1 && signOf(c[0], zero) * signOf(c[d], zero) < 0)
      return lo + newtonBisection(c, d, t, tolerance / width) * width;
    REAL split = clamp(t, 1.0 / 64.0, 63.0 / 64.0);
    REAL left[MAX_COEFFS];
    REAL right[MAX_COEFFS];
    deCasteljauSplit(c, d, split, left, right);
    REAL mid = lo + split * width;
    int s0 = signOf(left[0], zero);
    bool leftMayHoldRoot = false;
    for (int k = 1; k <= d; ++k)
      if (signOf(left[k], zero) != s0) leftMayHoldRoot = true;
    if (leftMayHoldRoot) {
      c = left;
      hi = mid;
    } else {
      c = right;
      lo = mid;
    }
  }
  REAL t = firstPolygonZero(c, d, zero);
  return t >= 0.0 ? lo + t * (hi - lo) : REAL(-1.0);
}
