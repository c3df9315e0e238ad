// Bernstein polynomials of degree d on [0,1], GPU twin of src/core/bernstein.h.
// REAL is float, or double where the program is built with REAL_IS_DOUBLE (GLSL 4.00).
// Arrays hold MAX_COEFFS = MAX_DEGREE + 1 floats; d <= MAX_DEGREE is a runtime value, so loops
// are not unrolled (a per-degree unrolled compile takes tens of seconds on llvmpipe).

// r(t) = Σ c_i B_i(t) by de Casteljau.
REAL evaluateBernstein(REAL c[MAX_COEFFS], int d, REAL t) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  REAL s = 1.0 - t;
  for (int level = 1; level <= d; ++level)
    for (int i = 0; i <= d - level; ++i) c[i] = s * c[i] + t * c[i + 1];
  return c[0];
}

// r'(t) = d (b_1 - b_0) where b_0, b_1 are de Casteljau's values one level before the last
// (the same as d Σ (c_{i+1} - c_i) B^{d-1}_i(t), without a degree-(d-1) call, so a program
// with a fixed degree keeps one constant loop bound).
REAL evaluateBernsteinDerivative(REAL c[MAX_COEFFS], int d, REAL t) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  if (d == 0) return REAL(0.0);
  REAL s = REAL(1.0) - t;
  for (int level = 1; level < d; ++level)
    for (int i = 0; i <= d - level; ++i) c[i] = s * c[i] + t * c[i + 1];
  return REAL(d) * (c[1] - c[0]);
}

// Splits c at t: left on [0,t], right on [t,1].
void deCasteljauSplit(REAL c[MAX_COEFFS], int d, REAL t, out REAL left[MAX_COEFFS], out REAL right[MAX_COEFFS]) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  REAL s = 1.0 - t;
  for (int i = 0; i < MAX_COEFFS; ++i) { left[i] = 0.0; right[i] = 0.0; }
  left[0] = c[0];
  right[d] = c[d];
  for (int level = 1; level <= d; ++level) {
    for (int i = 0; i <= d - level; ++i) c[i] = s * c[i] + t * c[i + 1];
    left[level] = c[0];
    right[d - level] = c[d - level];
  }
}

// The coefficients of r on [a, b] within [0,1].
void restrictBernstein(inout REAL c[MAX_COEFFS], int d, REAL a, REAL b) {
  d = FIXED_DEGREE == 1 ? MAX_DEGREE : d;
  REAL scratch[MAX_COEFFS];
  if (b < 1.0) deCasteljauSplit(c, d, b, c, scratch);
  if (a > 0.0) deCasteljauSplit(c, d, a / b, scratch, c);
}
