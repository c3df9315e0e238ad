// The working precision of the frustum-form passes.
//   REAL_IS_DOUBLE 0: REAL = float; textures hold four coefficients per RGBA texel (PACK 4).
//   REAL_IS_DOUBLE 1: REAL = double (GLSL 4.00); each coefficient is stored as a float pair
//     hi + lo (hi = float(v), lo = float(v - hi)), two per texel (PACK 2): ~48 bits.
// Why double: a high-degree f grows toward the corners of the frustum box far faster than it
// varies near the surface (x^28 at a clip radius of 1.5: corners ~1e12 times the values at the
// surface), so in float the ray coefficients drown in rounding noise.
#if REAL_IS_DOUBLE
#define REAL double
#define PACK 2
// Coefficient number `slot` (0 .. PACK-1) of a packed texel.
REAL unpack(vec4 texel, int slot) { return slot == 0 ? double(texel.x) + double(texel.y) : double(texel.z) + double(texel.w); }
vec2 split(REAL v) {
  float hi = float(v);
  return vec2(hi, float(v - double(hi)));
}
vec4 pack(REAL a, REAL b) { return vec4(split(a), split(b)); }
// M, N texels: (value hi, value lo, derivative hi, derivative lo).
REAL basisValue(vec4 texel) { return double(texel.x) + double(texel.y); }
REAL basisDerivative(vec4 texel) { return double(texel.z) + double(texel.w); }
#else
#define REAL float
#define PACK 4
REAL unpack(vec4 texel, int slot) { return texel[slot]; }
REAL basisValue(vec4 texel) { return texel.x; }
REAL basisDerivative(vec4 texel) { return texel.z; }
#endif
