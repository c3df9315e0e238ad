// Pass 2, per pixel (p, q) whose ray can meet the clip volume (drawn over its outline,
// outline.vert): the ray polynomial r(w) = Σ c_k B_k(w) with c_k = Σ_j N_qj T_pjk, and its
// first root in the clip interval. The shader never sees f: everything comes from G through T
// (column.frag). Its depth is the mask for shade.frag: 0 where there is a root, 1 elsewhere
// (certified: 0.25 where uncertain, 0.125 / 0.875 where the band window's halves decided).
// Why a mask: llvmpipe runs a fragment shader on 8 pixels at once and executes every
// instruction any of them needs (its branches skip nothing), so in one pass a pixel without a
// root paid for its neighbours' normal and shading; its early depth test skips a group of 8
// that all fail before the shader runs. A GPU skips such work the same way.
uniform TEXEL_BUFFER uT;     // from column.frag: texel p (d+1) KP + j KP + m = T_pj(PACK m ..)
uniform float uTolerance;    // root width in w
uniform float uZeroRelative; // |c| below this times max|c| counts as zero
uniform int uMaxSteps;
// The hierarchical frustum form (core/tile_ranges.h): per screen tile of uTileSize pixels,
// texel (q / uTileSize) uTileColumns + p / uTileSize holds a w-interval that contains every
// root of every ray of the tile ((2, -1) where there is none), so the search starts there.
uniform samplerBuffer uTileRange;
uniform int uTileSize;
uniform int uTileColumns;
#if CERTIFIED
// The certified path (lib/certified_root.glsl): in float, T comes from the CPU in double and
// uBound holds max_k B_pjk, B_pjk = Σ_i M_pi |g_ijk| (lib/contract.glsl's contractCertified);
// in double, uBound holds B for boundContract. uBoundUnit: the units of the ray's start bounds
// E_k (x: the contraction's rounding, y: the CPU stages' error; shaders/README.md, "Certified
// float").
uniform samplerBuffer uBound;
uniform vec2 uBoundUnit;
uniform float uPositionWorld; // δ in world units: the ray's δ in w is this over its length
// Certified double: bounds on the errors of ∂g/∂u (shade.frag's, from T') and ∂g/∂v at a root
// (GpuRenderer::setNormalBound): a certain root whose normal is not certain
// (lib/normal_bound.glsl) is marked, and the CPU's repair brings a normal from the formula.
uniform vec3 uGradientError;
#if !REAL_IS_DOUBLE
// The banded columns (core/column_bands.h): window i of band b = q / uBandRows of column p
// (0 the whole, 1 and 2 its halves) is texel (3 b + i) W + p of uBandWindow, (w0, w1), the
// window in w its T is restricted to ((2, -1) where no ray of the band meets the clip volume;
// a window too narrow to halve at a float is its own left half, with an empty right one); row
// q's local basis is uBandN's texel q (d+1) + j.
uniform samplerBuffer uBandN;
uniform samplerBuffer uBandWindow;
uniform int uBandRows;
#endif
#endif

// (w, its low part in double, ∂g/∂w, ∂g/∂v) at the root; (-1, 0, 0, 0) where the ray has none.
// CERTIFIED: y is 0 where the answer is certain, 1 where it is not (and depth 0.25: the
// repair's mask; shade.frag runs there too, on the repaired root).
layout(location = 0) out vec4 outRoot;

#if CONTRACTION_ONLY
// surfcast bench --passes (gpu::Pass::Contraction): the pass up to its first contraction, with
// no root finder, to split the root pass's time. It writes a sum over every coefficient (and
// bound), so that the compiler keeps all of the contraction, and depth 1: no root, no shading.
void contractionOnly(REAL c[MAX_COEFFS], REAL cv[MAX_COEFFS], float bound) {
  REAL sum = REAL(0.0);
  for (int k = 0; k < MAX_COEFFS; ++k) sum += c[k] + cv[k];
  outRoot = vec4(-1.0, float(sum), bound, 0.0);
  gl_FragDepth = 1.0;
}

#if CERTIFIED
float sumOf(BOUND(e)) {
  float sum = 0.0;
  for (int k = 0; k < MAX_COEFFS; ++k) sum += AT(e, k);
  return sum;
}
#endif
#endif

#if CERTIFIED && REAL_IS_DOUBLE
// Bounds on the errors of ∂g/∂u, ∂g/∂v, ∂g/∂w at the root (lib/normal_bound.glsl): ∂g/∂u and
// ∂g/∂v from the frame's bound (uGradientError: GpuRenderer::setNormalBound); ∂g/∂w from the
// ray's own coefficient bounds E_k through d Σ |ΔB| ≤ 2d, with the evaluation's rounding,
// (3d + 8) u max|c|.
vec3 gradientError(REAL c[MAX_COEFFS], BOUND(bound)) {
  float largestE = 0.0, largestC = 0.0;
  for (int k = 0; k < MAX_COEFFS; ++k) {
    if (k > MAX_DEGREE) break;
    largestE = max(largestE, AT(bound, k));
    largestC = max(largestC, abs(float(c[k])));
  }
  float d = float(MAX_DEGREE);
  return vec3(uGradientError.xy, 2.0 * d * (largestE + (3.0 * d + 8.0) * 1.1102230e-16 * largestC) * 1.001);
}
#endif

void main() {
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  outRoot = vec4(-1.0, 0.0, 0.0, 0.0);
  gl_FragDepth = 1.0;
  vec2 range = texelFetch(uTileRange, (q / uTileSize) * uTileColumns + p / uTileSize).xy;
  vec2 clip = pixelClipInterval(p, q, u, v);
  clip = vec2(max(clip.x, range.x), min(clip.y, range.y));
  if (!(clip.x < clip.y)) return;

  REAL c[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
  float rootDepth = 0.0, missDepth = 1.0; // gl_FragDepth with and without a root
  // The search runs on w' = (w - w0) / (w1 - w0) over a window [w0, w1]: [0, 1], or in
  // certified float the window the ray's band of rows is restricted to.
  vec2 window = vec2(0.0, 1.0);
#if CERTIFIED
  bool certain;
  BOUND(bound);
#if REAL_IS_DOUBLE
  contractBoth(uT, p, q, c, cv);
  boundContract(uBound, 0, p, q, uBoundUnit, bound);
#if CONTRACTION_ONLY
  contractionOnly(c, cv, sumOf(bound));
  return;
#endif
  float span = 1.0; // a width in w is span times the width in w'
  float delta = uPositionWorld / length(farPoint(u, v) - nearPoint(u, v));
  REAL root = certifiedFirstRoot(c, REAL(clip.x), REAL(clip.y), bound, REAL(uTolerance), REAL(delta), uMaxSteps,
                                 certain);
#else
  // The band's windows (core/column_bands.h, kBandWindows): the whole, then, only where that
  // leaves the ray uncertain, its halves in order (a root of the left half is the first).
  // One loop, so that the contraction and the finder are in the program once. Not with one
  // bound for all (LOCAL_BOUNDS 0, degree 32 and up): there the halves decided too little for
  // what they cost (the compact formula at 512² without fp64, one frame: degree 32 59% of the
  // rays to the CPU, 11.9 s, without them, 41%, 13.9 s, with; degree 36 61%, 16.6 s, and
  // 53%, 21.4 s).
  // HALVES_FIRST (GpuRenderer::halvesFirst; below degree 13 chosen per frame, chooseHalvesFirst):
  // from degree 13 the halves alone, left then right,
  // without the whole: there the search on the whole window took so many more steps than on a
  // half that two halves cost less than one whole (the compact formula at degree 20 without
  // fp64: 327-353 -> 224-237 ms a frame at 512²), where at degree 6 most rays would pay for
  // both (Barth: 44 -> 70-83 ms, 56% of its rays on the right); shaders/README.md, "The
  // windows' halves", has the A/B.
  float delta = uPositionWorld / length(farPoint(u, v) - nearPoint(u, v));
  float span = 1.0;
  REAL root = REAL(-1.0);
  certain = true;
  int band = (q / uBandRows) * BAND_WINDOWS;
  vec2 whole = texelFetch(uBandWindow, band * uImageSize.x + p).xy;
  if (!(whole.x < whole.y && clip.x < whole.y && whole.x < clip.y)) return; // the ray misses the band's window
  for (int i = HALVES_FIRST; i < (LOCAL_BOUNDS == 1 ? BAND_WINDOWS : 1); ++i) {
    int column = (band + i) * uImageSize.x + p;
    vec2 here = texelFetch(uBandWindow, column).xy;
    vec2 local = clamp((clip - here.x) / (here.y - here.x), 0.0, 1.0);
    if (!(here.x < here.y && local.x < local.y)) continue; // not in this half: the other decides
    contractCertified(uT, uBound, uBandN, 0, 0, column, q, uBoundUnit, c, cv, bound);
#if CONTRACTION_ONLY
    contractionOnly(c, cv, sumOf(bound));
    return;
#endif
    window = here;
    span = here.y - here.x;
    root = certifiedFirstRoot(c, REAL(local.x), REAL(local.y), bound, REAL(uTolerance / span), REAL(delta / span),
                              uMaxSteps, certain);
    if (i == 0 ? certain : !certain || root >= REAL(0.0)) break; // decided, or a half could not
    // Here the whole window left the ray uncertain, or the left half holds no root, for certain.
    // After the whole, such rays keep depths of their own, 0.125 with a root and 0.875 without
    // (shade.frag's test passes below 0.5), which GpuRenderer::countHalves counts: they cost the
    // GPU a second or third contraction and search, and where fp64 is as fast as float, auto
    // weighs them as it weighs the CPU's repairs (noteCertifiedFrame). With HALVES_FIRST the
    // right half is the ordinary cost, and no ray keeps those depths.
    if (HALVES_FIRST == 0) {
      rootDepth = 0.125;
      missDepth = 0.875;
    }
  }
#endif
  if (!certain) {
    outRoot = vec4(-1.0, 1.0, 0.0, 0.0);
    gl_FragDepth = 0.25;
    return;
  }
#else
  const float span = 1.0;
  contractBoth(uT, p, q, c, cv);
#if CONTRACTION_ONLY
  contractionOnly(c, cv, 0.0);
  return;
#endif
  REAL root = firstRoot(c, REAL(clip.x), REAL(clip.y), REAL(uTolerance), REAL(uZeroRelative), uMaxSteps);
#endif
  if (root < REAL(0.0)) {
    gl_FragDepth = missDepth;
    return;
  }
  REAL w = REAL(window.x) + root * REAL(span); // exact on [0, 1]
  float high = float(w);
  // ∂g/∂w and ∂g/∂v for the normal: cv_k = Σ_j N'_qj T_pjk comes with c from the same texels
  // of T, so shade.frag needs only T' (∂g/∂u). dw' / dw = 1 / span.
  float gw = float(evaluateBernsteinDerivative(c, root)) / span, gv = float(evaluateBernstein(cv, root));
#if CERTIFIED && REAL_IS_DOUBLE
  // In double only: in certified float the bound of shade.frag's ∂g/∂u, from T' over the whole
  // depth (max |T'| of the column), left 28-47% of Endraß's and Sarti's default views to the CPU
  // (256², against 0.04-0.1%): float's normals stay uncertified until T' is local too.
  if (!normalCertainWithoutU(frustumJacobian(u, v, high), gv, gw, gradientError(c, bound))) {
    outRoot = vec4(-1.0, 1.0, 0.0, 0.0);
    gl_FragDepth = 0.25;
    return;
  }
#endif
  outRoot = vec4(high, REAL_IS_DOUBLE == 1 ? float(w - REAL(high)) : 0.0, gw, gv);
  gl_FragDepth = rootDepth;
}
