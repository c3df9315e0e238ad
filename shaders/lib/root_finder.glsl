// The first root of a Bernstein polynomial in [a, b], GPU twin of src/core/root_finder.h
// (Mørken & Reimers: subdivide at the control polygon's first zero). Same steps:
//   one strict sign -> no root here: restart on the rest of the ray [hi, b];
//   one sign change with c_0, c_d of opposite sign -> isolated: safeguarded Newton;
//   else split at the polygon's first zero, keep the left part if it may hold a root.

int signOf(float v, float zero) { return v > zero ? 1 : (v < -zero ? -1 : 0); }

int signChanges(float c[MAX_COEFFS], int d, float zero) {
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
float firstPolygonZero(float c[MAX_COEFFS], int d, float zero) {
  int s0 = signOf(c[0], zero);
  if (s0 == 0) return 0.0;
  for (int k = 0; k < d; ++k) {
    int s1 = signOf(c[k + 1], zero);
    if (s1 == 0) return float(k + 1) / float(d);
    if (s1 != s0) return (float(k) + c[k] / (c[k] - c[k + 1])) / float(d);
  }
  return -1.0;
}

float newtonBisection(float c[MAX_COEFFS], int d, float t, float tol) {
  float lo = 0.0, hi = 1.0;
  bool increasing = c[d] > c[0];
  for (int it = 0; it < 40 && hi - lo > tol; ++it) {
    float f = evaluateBernstein(c, d, t);
    if (f == 0.0) return t;
    if ((f > 0.0) == increasing) hi = t; else lo = t;
    float df = evaluateBernsteinDerivative(c, d, t);
    float next = df != 0.0 ? t - f / df : -1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (abs(next - t) < tol) return next;
    t = next;
  }
  return 0.5 * (lo + hi);
}

// Returns the root in w, or -1 when there is none in [a, b].
float firstRoot(float original[MAX_COEFFS], int d, float a, float b, float tolerance, float zeroRelative, int maxSteps) {
  if (!(a < b)) return -1.0;
  float scale = 0.0;
  for (int k = 0; k <= d; ++k) scale = max(scale, abs(original[k]));
  if (scale == 0.0) return -1.0;
  float zero = zeroRelative * scale;
  float c[MAX_COEFFS] = original;
  restrictBernstein(c, d, a, b);
  float lo = a, hi = b;
  for (int step = 0; step < maxSteps; ++step) {
    float t = firstPolygonZero(c, d, zero);
    if (t < 0.0) {
      // No root in [lo, hi]: continue on the rest of the ray.
      if (hi >= b) return -1.0;
      lo = hi;
      hi = b;
      c = original;
      restrictBernstein(c, d, lo, hi);
      continue;
    }
    float width = hi - lo;
    if (t == 0.0 || width <= tolerance) return lo + t * width;
    if (signChanges(c, d, zero) == 1 && signOf(c[0], zero) * signOf(c[d], zero) < 0)
      return lo + newtonBisection(c, d, t, tolerance / width) * width;
    float split = clamp(t, 1.0 / 64.0, 63.0 / 64.0);
    float left[MAX_COEFFS];
    float right[MAX_COEFFS];
    deCasteljauSplit(c, d, split, left, right);
    float mid = lo + split * width;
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
  float t = firstPolygonZero(c, d, zero);
  return t >= 0.0 ? lo + t * (hi - lo) : -1.0;
}
