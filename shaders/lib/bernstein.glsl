// Bernstein polynomials of degree d on [0,1], GPU twin of src/core/bernstein.h.
// REAL is float, or double where the program is built with REAL_IS_DOUBLE (GLSL 4.00).
// Arrays hold MAX_COEFFS >= MAX_DEGREE + 1 entries. The degree d is the program's MAX_DEGREE, a
// constant (one program per degree), so the loops unroll and index the arrays with constants
// only, and llvmpipe keeps them in registers (several times faster frames than a runtime degree).

// r(t) = Σ c_i B_i(t) by the Volk–Schumaker scheme: Horner in s = 1 - t, with t^k and C(d,k)
// built up on the way. O(d) (de Casteljau is O(d^2)), no division by t or s, so it is stable on
// all of [0,1]; with a fixed degree the binomials fold to constants.
// Term k of the scheme, of degree d: power = t^k, binom = C(d, k), acc the sum so far times s.
void volkSchumakerTerm(int d, int k, REAL ck, REAL t, REAL s, inout REAL power, inout REAL binom, inout REAL acc) {
  power *= t;
  binom = binom * REAL(d - k + 1) * kInverse[k];
  acc = (acc + power * binom * ck) * s;
}

REAL evaluateBernstein(REAL c[MAX_COEFFS], REAL t) {
  const int d = MAX_DEGREE;
  if (d == 0) return c[0];
  REAL s = REAL(1.0) - t;
  REAL power = REAL(1.0); // t^k
  REAL binom = REAL(1.0); // C(d, k)
  REAL acc = c[0] * s;
  for (int k = 1; k < min(d, UNROLL); ++k) volkSchumakerTerm(d, k, c[k], t, s, power, binom, acc);
  for (int k = UNROLL; k < d; ++k) volkSchumakerTerm(d, k, c[k], t, s, power, binom, acc);
  return acc + power * t * c[d];
}

// r'(t) = d Σ (c_{i+1} - c_i) B^{d-1}_i(t), the same scheme on the differences.
REAL evaluateBernsteinDerivative(REAL c[MAX_COEFFS], REAL t) {
  const int d = MAX_DEGREE;
  if (d == 0) return REAL(0.0);
  int e = d - 1;
  REAL s = REAL(1.0) - t;
  REAL power = REAL(1.0);
  REAL binom = REAL(1.0);
  REAL acc = (c[1] - c[0]) * s;
  for (int k = 1; k < min(e, UNROLL); ++k) volkSchumakerTerm(e, k, c[k + 1] - c[k], t, s, power, binom, acc);
  for (int k = UNROLL; k < e; ++k) volkSchumakerTerm(e, k, c[k + 1] - c[k], t, s, power, binom, acc);
  return e == 0 ? REAL(d) * (c[1] - c[0]) : REAL(d) * (acc + power * t * (c[d] - c[d - 1]));
}

// Mesa's NIR unrolls loops of up to 32 iterations. From degree 33 the split's inner loops stayed
// loops, and Mesa 22.3's llvmpipe then computed wrong coefficients (an empty image in double, a
// shrunken blob in float; tests/loop_unroll_test.cpp is the minimal reproducer). Each is written
// as two loops, [0, UNROLLED_END) and [UNROLLED_END, MAX_DEGREE), of at most 32 iterations each.
const int UNROLLED_END = MAX_DEGREE < 32 ? MAX_DEGREE : 32;

// Splits c at t: left on [0,t], right on [t,1].
void deCasteljauSplit(REAL c[MAX_COEFFS], REAL t, out REAL left[MAX_COEFFS], out REAL right[MAX_COEFFS]) {
  REAL s = 1.0 - t;
  for (int i = 0; i < min(MAX_COEFFS, UNROLL); ++i) { left[i] = 0.0; right[i] = 0.0; }
  for (int i = UNROLL; i < MAX_COEFFS; ++i) { left[i] = 0.0; right[i] = 0.0; }
  // Only constant array indices, whether or not the compiler unrolls the level loop (Mesa's
  // NIR stops unrolling it from about degree 8, and a level-dependent index then puts the
  // arrays in memory, several times slower). The triangle runs in place, so c ends as the right part
  // (entry i last written at level d - i); left fills as a shift register (entry `level` is
  // c_0 after `level` levels).
  left[MAX_DEGREE] = c[0];
  for (int level = 1; level <= MAX_DEGREE; ++level) {
    for (int i = 0; i < UNROLLED_END; ++i)
      if (i <= MAX_DEGREE - level) c[i] = s * c[i] + t * c[i + 1];
    for (int i = UNROLLED_END; i < MAX_DEGREE; ++i)
      if (i <= MAX_DEGREE - level) c[i] = s * c[i] + t * c[i + 1];
    for (int i = 0; i < UNROLLED_END; ++i) left[i] = left[i + 1];
    for (int i = UNROLLED_END; i < MAX_DEGREE; ++i) left[i] = left[i + 1];
    left[MAX_DEGREE] = c[0];
  }
  right = c;
}

// The coefficients of r on [a, b] within [0,1].
void restrictBernstein(inout REAL c[MAX_COEFFS], REAL a, REAL b) {
  REAL scratch[MAX_COEFFS];
  if (b < 1.0) deCasteljauSplit(c, b, c, scratch);
  if (a > 0.0) deCasteljauSplit(c, a / b, scratch, c);
}
