// A test pass, not drawn by the renderer (tests/certified_probe_test.cpp): the certified first
// root (lib/certified_root.glsl) on rows of coefficients, one row per fragment (x = row), so that
// each decision can be checked against the exact roots of the row's polynomial. Row r: texels
// r KR .. r KR + KR - 1 of uRows hold, packed by PACK, c_0 .. c_d, then a, b (the interval) and
// e, the start bound of every coefficient (|ĉ_k − c_k| <= e): MAX_DEGREE + 4 values,
// KR = ceil((MAX_DEGREE + 4) / PACK).
uniform TEXEL_BUFFER uRows;
uniform float uTolerance;
uniform float uPositionWidth; // δ in w
uniform int uMaxSteps;

layout(location = 0) out vec4 outRoot; // (w or -1, 1 where certain, next, within)

REAL rowValue(int row, int i) {
  const int kr = (MAX_DEGREE + 4 + PACK - 1) / PACK;
  return unpack(FETCH(uRows, row * kr + i / PACK), i - (i / PACK) * PACK);
}

void main() {
  int row = int(gl_FragCoord.x);
  REAL c[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) c[k] = k <= MAX_DEGREE ? rowValue(row, k) : REAL(0.0);
  for (int k = UNROLL; k < MAX_COEFFS; ++k) c[k] = k <= MAX_DEGREE ? rowValue(row, k) : REAL(0.0);
  REAL a = rowValue(row, MAX_DEGREE + 1), b = rowValue(row, MAX_DEGREE + 2);
  float e = float(rowValue(row, MAX_DEGREE + 3));
  BOUND(bound);
#if LOCAL_BOUNDS
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) bound[k] = k <= MAX_DEGREE ? e : 0.0;
  for (int k = UNROLL; k < MAX_COEFFS; ++k) bound[k] = k <= MAX_DEGREE ? e : 0.0;
#else
  bound = e;
#endif
  bool certain;
  REAL next, within;
  REAL w = certifiedFirstRootWidths(c, a, b, bound, REAL(uTolerance), REAL(uPositionWidth), REAL(uPositionWidth),
                                    uMaxSteps, certain, next, within);
  outRoot = vec4(float(w), certain ? 1.0 : 0.0, float(next), float(within));
}
