// Bernstein polynomials of degree d on [0,1], GPU twin of src/core/bernstein.h.
// Arrays hold MAX_COEFFS = MAX_DEGREE + 1 floats; d <= MAX_DEGREE is a runtime value, so loops
// are not unrolled (a per-degree unrolled compile takes tens of seconds on llvmpipe).

// r(t) = Σ c_i B_i(t) by de Casteljau.
float evaluateBernstein(float c[MAX_COEFFS], int d, float t) {
  float s = 1.0 - t;
  for (int level = 1; level <= d; ++level)
    for (int i = 0; i <= d - level; ++i) c[i] = s * c[i] + t * c[i + 1];
  return c[0];
}

// r'(t) = d Σ (c_{i+1} - c_i) B^{d-1}_i(t).
float evaluateBernsteinDerivative(float c[MAX_COEFFS], int d, float t) {
  if (d == 0) return 0.0;
  for (int i = 0; i < d; ++i) c[i] = c[i + 1] - c[i];
  return float(d) * evaluateBernstein(c, d - 1, t);
}

// Splits c at t: left on [0,t], right on [t,1].
void deCasteljauSplit(float c[MAX_COEFFS], int d, float t, out float left[MAX_COEFFS], out float right[MAX_COEFFS]) {
  float s = 1.0 - t;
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
void restrictBernstein(inout float c[MAX_COEFFS], int d, float a, float b) {
  float scratch[MAX_COEFFS];
  if (b < 1.0) deCasteljauSplit(c, d, b, c, scratch);
  if (a > 0.0) deCasteljauSplit(c, d, a / b, scratch, c);
}
