// The working precision of the frustum-form passes.
//   REAL_IS_DOUBLE 0: REAL = float; textures hold four coefficients per RGBA32F texel (PACK 4).
//   REAL_IS_DOUBLE 1: REAL = double (GLSL 4.00); textures and the G block hold two doubles per
//     RGBA32UI texel, each as its two 32-bit halves (PACK 2), read with packDouble2x32: all 53
//     bits (float pairs hi + lo kept ~48) and no conversion (no faster on llvmpipe, though).
// TEXEL, TEXEL_SAMPLER and TEXEL_BUFFER: the texel type, and the sampler types of those
// textures and of texel arrays of the same format (FLOAT_BUFFER, UINT_BUFFER: the target's
// prelude, shaders/target/).
// Why double: a high-degree f grows toward the corners of the frustum box far faster than it
// varies near the surface (x^28 at a clip radius of 1.5: corners ~1e12 times the values at the
// surface), so in float the ray coefficients drown in rounding noise.
#if REAL_IS_DOUBLE
#define REAL double
#define PACK 2
#define TEXEL uvec4
#define TEXEL_SAMPLER usampler2D
#define TEXEL_BUFFER UINT_BUFFER
// Coefficient number `slot` (0 .. PACK-1) of a packed texel.
REAL unpack(uvec4 texel, int slot) { return packDouble2x32(slot == 0 ? texel.xy : texel.zw); }
uvec4 pack(REAL a, REAL b) { return uvec4(unpackDouble2x32(a), unpackDouble2x32(b)); }
// M, N texels: (value, derivative).
REAL basisValue(uvec4 texel) { return packDouble2x32(texel.xy); }
REAL basisDerivative(uvec4 texel) { return packDouble2x32(texel.zw); }
#else
#define REAL float
#define PACK 4
#define TEXEL vec4
#define TEXEL_SAMPLER sampler2D
#define TEXEL_BUFFER FLOAT_BUFFER
REAL unpack(vec4 texel, int slot) { return texel[slot]; }
// M, N texels: (value, 0, derivative, 0).
REAL basisValue(vec4 texel) { return texel.x; }
REAL basisDerivative(vec4 texel) { return texel.z; }
#endif

// Loops over the coefficients: Mesa's NIR unrolls a loop of at most 32 steps, and a loop it
// leaves rolled that indexes an array with its counter is computed wrong by Mesa 22.3's
// llvmpipe, in some lanes of a group (tests/loop_unroll_test.cpp; tests/layers_test.cpp,
// HighDegreeNestedSurfacesAgree). From degree 32 (up to 44 coefficients) such a loop over
// [first, end) is written as two, [first, min(end, UNROLL)) and [UNROLL, end), each unrolled:
// constant indices only. (A body of more than ~26 instructions a step is not unrolled even so,
// and must not index by its counter.)
#define UNROLL 32

// The certified finder's bounds (lib/certified_root.glsl says why): one per coefficient
// (LOCAL_BOUNDS 1, set by CertifiedFramePlan::localBounds: in float; BOUND(e) an
// array, AT(e, k) its entry k), else one for all (a scalar).
// CHOOSE_BOUND(to, c, a, b): to = c ? a : b, entry by entry where they are arrays (GLSL ES, as
// WebGL's compiler enforces, has no ?: on arrays; the two loops as UNROLL says).
#if LOCAL_BOUNDS
#define BOUND(name) float name[MAX_COEFFS]
#define AT(e, k) e[k]
#define CHOOSE_BOUND(to, c, a, b)                                                                  \
  for (int kc_ = 0; kc_ < min(MAX_COEFFS, UNROLL); ++kc_) to[kc_] = (c) ? a[kc_] : b[kc_];         \
  for (int kc_ = UNROLL; kc_ < MAX_COEFFS; ++kc_) to[kc_] = (c) ? a[kc_] : b[kc_]
#else
#define BOUND(name) float name
#define AT(e, k) e
#define CHOOSE_BOUND(to, c, a, b) to = (c) ? a : b
#endif

// 1/k for k = 0..40 (entry 0 unused), folded by the compiler in the working precision: the
// O(d) Bernstein evaluation builds C(d,k) with multiplications only (a division per term in
// double costs more than the rest of the term on llvmpipe).
#if REAL_IS_DOUBLE
const double kInverse[41] = double[](0.0LF, 1.0LF, 1.0LF / 2.0LF, 1.0LF / 3.0LF, 1.0LF / 4.0LF, 1.0LF / 5.0LF, 1.0LF / 6.0LF, 1.0LF / 7.0LF, 1.0LF / 8.0LF, 1.0LF / 9.0LF, 1.0LF / 10.0LF, 1.0LF / 11.0LF, 1.0LF / 12.0LF, 1.0LF / 13.0LF, 1.0LF / 14.0LF, 1.0LF / 15.0LF, 1.0LF / 16.0LF, 1.0LF / 17.0LF, 1.0LF / 18.0LF, 1.0LF / 19.0LF, 1.0LF / 20.0LF, 1.0LF / 21.0LF, 1.0LF / 22.0LF, 1.0LF / 23.0LF, 1.0LF / 24.0LF, 1.0LF / 25.0LF, 1.0LF / 26.0LF, 1.0LF / 27.0LF, 1.0LF / 28.0LF, 1.0LF / 29.0LF, 1.0LF / 30.0LF, 1.0LF / 31.0LF, 1.0LF / 32.0LF, 1.0LF / 33.0LF, 1.0LF / 34.0LF, 1.0LF / 35.0LF, 1.0LF / 36.0LF, 1.0LF / 37.0LF, 1.0LF / 38.0LF, 1.0LF / 39.0LF, 1.0LF / 40.0LF);
#else
const float kInverse[41] = float[](0.0, 1.0, 1.0 / 2.0, 1.0 / 3.0, 1.0 / 4.0, 1.0 / 5.0, 1.0 / 6.0, 1.0 / 7.0, 1.0 / 8.0, 1.0 / 9.0, 1.0 / 10.0, 1.0 / 11.0, 1.0 / 12.0, 1.0 / 13.0, 1.0 / 14.0, 1.0 / 15.0, 1.0 / 16.0, 1.0 / 17.0, 1.0 / 18.0, 1.0 / 19.0, 1.0 / 20.0, 1.0 / 21.0, 1.0 / 22.0, 1.0 / 23.0, 1.0 / 24.0, 1.0 / 25.0, 1.0 / 26.0, 1.0 / 27.0, 1.0 / 28.0, 1.0 / 29.0, 1.0 / 30.0, 1.0 / 31.0, 1.0 / 32.0, 1.0 / 33.0, 1.0 / 34.0, 1.0 / 35.0, 1.0 / 36.0, 1.0 / 37.0, 1.0 / 38.0, 1.0 / 39.0, 1.0 / 40.0);
#endif
