// A test pass, not drawn by the renderer (tests/gpu_twin_test.cpp): the GLSL root finder and
// Bernstein evaluation on rows of coefficients read from a buffer texture, one row per
// fragment (x = row), so that every value can be compared with the C++ twins
// (core/root_finder.h, core/bernstein.h). Row r: texels r KR .. r KR + KR - 1 of uRows hold,
// packed by PACK (lib/precision.glsl), c_0 .. c_d, then a, b (the interval) and t (where B and
// B' are evaluated): MAX_DEGREE + 4 values, KR = ceil((MAX_DEGREE + 4) / PACK).
uniform TEXEL_BUFFER uRows;
uniform float uTolerance;
uniform int uMaxSteps;

layout(location = 0) out vec4 outFirst;  // (first root in [a, b] or -1, sign changes, 0, 1)
layout(location = 1) out vec4 outValues; // B(t) and B'(t), each as float hi + lo (exact in double)

REAL rowValue(int row, int i) {
  const int kr = (MAX_DEGREE + 4 + PACK - 1) / PACK;
  return unpack(FETCH(uRows, row * kr + i / PACK), i - (i / PACK) * PACK);
}

vec2 split(REAL v) {
  float hi = float(v);
  return vec2(hi, float(v - REAL(hi)));
}

void main() {
  int row = int(gl_FragCoord.x);
  REAL c[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) c[k] = k <= MAX_DEGREE ? rowValue(row, k) : REAL(0.0);
  for (int k = UNROLL; k < MAX_COEFFS; ++k) c[k] = k <= MAX_DEGREE ? rowValue(row, k) : REAL(0.0);
  REAL a = rowValue(row, MAX_DEGREE + 1), b = rowValue(row, MAX_DEGREE + 2), t = rowValue(row, MAX_DEGREE + 3);
  REAL w = firstRoot(c, a, b, REAL(uTolerance), REAL(0.0), uMaxSteps);
  outFirst = vec4(float(w), float(signChanges(c, REAL(0.0))), 0.0, 1.0);
  outValues = vec4(split(evaluateBernstein(c, t)), split(evaluateBernsteinDerivative(c, t)));
}
