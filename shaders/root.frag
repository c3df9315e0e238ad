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
uniform FLOAT_BUFFER uTileRange;
uniform int uTileSize;
uniform int uTileColumns;
#if CERTIFIED
// The certified path (lib/certified_root.glsl): in float, T comes from the CPU in double and
// uBound holds max_k B_pjk, B_pjk = Σ_i M_pi |g_ijk| (lib/contract.glsl's contractCertified);
// in double, uBound holds B for boundContract. uBoundUnit: the units of the ray's start bounds
// E_k (x: the contraction's rounding, y: the CPU stages' error; shaders/README.md, "Certified
// float").
uniform FLOAT_BUFFER uBound;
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
uniform FLOAT_BUFFER uBandN;
uniform FLOAT_BUFFER uBandWindow;
uniform int uBandRows;
// A deep band's windows (z, w of uBandWindow: e' and e^v, both > 0) have T' and T^v of their
// own, in uT's layout.
uniform FLOAT_BUFFER uBandTPrime;
uniform FLOAT_BUFFER uBandTV;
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
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) sum += c[k] + cv[k];
  for (int k = UNROLL; k < MAX_COEFFS; ++k) sum += c[k] + cv[k];
  outRoot = vec4(-1.0, float(sum), bound, 0.0);
  gl_FragDepth = 1.0;
}

#if CERTIFIED
float sumOf(BOUND(e)) {
  float sum = 0.0;
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) sum += AT(e, k);
  for (int k = UNROLL; k < MAX_COEFFS; ++k) sum += AT(e, k);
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
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k) {
    largestE = max(largestE, AT(bound, k));
    largestC = max(largestC, abs(float(c[k])));
  }
  for (int k = UNROLL; k <= MAX_DEGREE; ++k) {
    largestE = max(largestE, AT(bound, k));
    largestC = max(largestC, abs(float(c[k])));
  }
  float d = float(MAX_DEGREE);
  return vec3(uGradientError.xy, 2.0 * d * (largestE + (3.0 * d + 8.0) * 1.1102230e-16 * largestC) * 1.001);
}
#endif

#if CERTIFIED && !REAL_IS_DOUBLE && DEEP_BANDS
// A deep band's root (core/column_bands.h, tPrimeBands, tVBands): ∇g from its window alone,
// ∂g/∂u from its T', ∂g/∂v from its T^v, both with the band's N, ∂g/∂w from c, each with its
// bound, and whether the normal they give is certain (lib/normal_bound.glsl). Why: zoomed in,
// the column's T' spans the whole depth, and its float rounding is many times ∂g/∂u near the
// surface; T with N' multiplies T's rounding by up to 2d over the band's height. The bounds:
// E'_k = unit.x A'_k + e', E^v_k = unit.x A^v_k + e^v, each through an evaluation
// (evaluationBound); ∂g/∂w's as in certified double's gradientError, over the window's span. The root is within `width` (w') of the true one, so
// each bound also takes the derivative's change over it: |r'| <= 2d max|c| for ∂g/∂u and ∂g/∂v,
// |r''| <= 4d(d - 1) max|c| for ∂g/∂w (c within its bounds). One bound per coefficient only
// (LOCAL_BOUNDS, certified float at every degree): in double such a root is marked.
#if LOCAL_BOUNDS
// deepNormalCertain's largest terms over the coefficients k <= d, one k.
void largestTerms(float ek, REAL ck, REAL cuk, REAL cvk, float euk, float evk, inout float largestE,
                  inout float largestC, inout float largestU, inout float largestV, inout float largestEu,
                  inout float largestEv) {
  largestE = max(largestE, ek);
  largestC = max(largestC, abs(ck));
  largestU = max(largestU, abs(cuk) + euk);
  largestV = max(largestV, abs(cvk) + evk);
  largestEu = max(largestEu, euk);
  largestEv = max(largestEv, evk);
}

// Entry k of r' degree-raised back to d: (k / d) D_{k-1} + (1 - k / d) D_k, D_k = d (c_{k+1} - c_k).
REAL raisedSlope(REAL c[MAX_COEFFS], int k) {
  float d = float(MAX_DEGREE);
  float lower = k > 0 && k <= MAX_DEGREE ? d * float(c[k] - c[max(k - 1, 0)]) : 0.0;
  float upper = k < MAX_DEGREE ? d * float(c[min(k + 1, MAX_COEFFS - 1)] - c[k]) : 0.0;
  return k <= MAX_DEGREE ? (float(k) * lower + (d - float(k)) * upper) / d : 0.0;
}
#endif

bool deepNormalCertain(int column, int q, vec3 jacobianOf, REAL root, float span, float width, REAL c[MAX_COEFFS],
                       BOUND(bound), float primeError, float vError, out vec3 g) {
  g = vec3(0.0);
#if LOCAL_BOUNDS
  const int n = MAX_DEGREE + 1;
  const int kp = KP;
  REAL cu[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
  float au[MAX_COEFFS], av[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) { cu[k] = 0.0; cv[k] = 0.0; au[k] = 0.0; av[k] = 0.0; }
  for (int k = UNROLL; k < MAX_COEFFS; ++k) { cu[k] = 0.0; cv[k] = 0.0; au[k] = 0.0; av[k] = 0.0; }
  int row = column * n * kp;
  for (int j = 0; j < n; ++j) {
    float b = FETCH(uBandN, q * n + j).x;
    for (int m = 0; m < kp; ++m) {
      vec4 tp = FETCH(uBandTPrime, row + j * kp + m);
      vec4 tv = FETCH(uBandTV, row + j * kp + m);
      for (int s = 0; s < 4; ++s) {
        cu[4 * m + s] += b * tp[s];
        au[4 * m + s] += b * abs(tp[s]);
        cv[4 * m + s] += b * tv[s];
        av[4 * m + s] += b * abs(tv[s]);
      }
    }
  }
  float eu[MAX_COEFFS], ev[MAX_COEFFS];
  float largestE = 0.0, largestC = 0.0, largestU = 0.0, largestV = 0.0, largestEu = 0.0, largestEv = 0.0;
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) {
    eu[k] = k <= MAX_DEGREE ? uBoundUnit.x * au[k] + primeError : 0.0;
    ev[k] = k <= MAX_DEGREE ? uBoundUnit.x * av[k] + vError : 0.0;
  }
  for (int k = UNROLL; k < MAX_COEFFS; ++k) {
    eu[k] = k <= MAX_DEGREE ? uBoundUnit.x * au[k] + primeError : 0.0;
    ev[k] = k <= MAX_DEGREE ? uBoundUnit.x * av[k] + vError : 0.0;
  }
  for (int k = MAX_DEGREE + 1; k < MAX_COEFFS; ++k) { cu[k] = 0.0; cv[k] = 0.0; }
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k)
    largestTerms(bound[k], c[k], cu[k], cv[k], eu[k], ev[k], largestE, largestC, largestU, largestV, largestEu,
                 largestEv);
  for (int k = UNROLL; k <= MAX_DEGREE; ++k)
    largestTerms(bound[k], c[k], cu[k], cv[k], eu[k], ev[k], largestE, largestC, largestU, largestV, largestEu,
                 largestEv);
  float d = float(MAX_DEGREE);
  // ∂g/∂w over the width: r'' at the root, from r' degree-raised back to d (exact), to its float
  // error (2d max E through each derivative, and the evaluations'), plus the width times
  // |r'''| <= 8d(d - 1)(d - 2) max|c|.
  REAL slope[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) slope[k] = raisedSlope(c, k);
  for (int k = UNROLL; k < MAX_COEFFS; ++k) slope[k] = raisedSlope(c, k);
  float bend = abs(float(evaluateBernsteinDerivative(slope, root))) +
               4.0 * d * d * (largestE + (3.0 * d + 8.0) * kUnit * largestC);
  float errorW = (2.0 * d * (largestE + (3.0 * d + 8.0) * kUnit * largestC) +
                  width * (bend + 8.0 * d * (d - 1.0) * (d - 2.0) * width * (largestC + largestE))) * 1.001 / span;
  g = vec3(float(evaluateBernstein(cu, root)), float(evaluateBernstein(cv, root)),
           float(evaluateBernsteinDerivative(c, root)) / span);
  // ∂g/∂u and ∂g/∂v over the width: their slope at the root (to its float error, 2d max E +
  // the evaluation's) plus the width times |r''| <= 4d(d - 1) max|c|: a far window's largest
  // coefficients, at its other end, kept Togliatti's normals near a window's start uncertain.
  float slopeU = abs(float(evaluateBernsteinDerivative(cu, root))) +
                 2.0 * d * (largestEu + (3.0 * d + 8.0) * kUnit * largestU);
  float slopeV = abs(float(evaluateBernsteinDerivative(cv, root))) +
                 2.0 * d * (largestEv + (3.0 * d + 8.0) * kUnit * largestV);
  float curve = 4.0 * d * (d - 1.0) * width;
  vec3 error = vec3(evaluationBound(cu, eu, root) + width * (slopeU + curve * largestU) * 1.001,
                    evaluationBound(cv, ev, root) + width * (slopeV + curve * largestV) * 1.001, errorW);
  return normalCertain(frustumJacobian(jacobianOf.x, jacobianOf.y, jacobianOf.z), g, error);
#else
  return false;
#endif
}
#endif

// Marks the ray uncertain: the repair's mask (depth 0.25) and y = 1.
void markUncertain() {
  outRoot = vec4(-1.0, 1.0, 0.0, 0.0);
  gl_FragDepth = 0.25;
}

// Marks a certain root at w whose normal is not certain: the repair's mask and y = 2; the CPU
// takes the normal from the formula's gradient at w (GpuRenderer::repair), as the CPU renderer
// takes those it cannot certify.
void markNormalWanted(float w) {
  outRoot = vec4(w, 2.0, 0.0, 0.0);
  gl_FragDepth = 0.25;
}

#if CERTIFIED && !REAL_IS_DOUBLE
// Certified float's first root over the band's windows (core/column_bands.h, kBandWindows): the
// whole, then, only where that leaves the ray uncertain, its halves in order (a root of the left
// half is the first). One loop, so that the contraction and the finder are in the program once.
// Not with one bound for all (LOCAL_BOUNDS 0, in double): there the halves decided too little for
// what they cost (docs/benchmarks.md).
// HALVES_FIRST (CertifiedFramePlan::halvesFirst; below degree 13 chosen per frame,
// CertifiedFramePlan::beginFrame): from degree 13 the halves alone, left then right, without the
// whole: there the search on the whole window took so many more steps than on a half that two
// halves cost less than one whole, where at degree 6 most rays would pay for both
// (shaders/README.md, "The windows' halves").
// Returns false where main must stop: the ray misses the band's window (no root), or
// CONTRACTION_ONLY wrote its sum. Else root (in w' on `window`, span = its width), certain, the
// coefficients and bounds of the window that decided it (uBandWindow's texel `decided`, read as
// decidedTexel), and isolatedDelta, how far its root may be from the true one, in w'.
bool bandWindowsRoot(int p, int q, vec2 clip, float delta, out REAL c[MAX_COEFFS], out REAL cv[MAX_COEFFS],
                     out BOUND(bound), out REAL root, out bool certain, out vec2 window, out float span,
                     out int decided, out vec4 decidedTexel, out float isolatedDelta, inout float rootDepth,
                     inout float missDepth) {
  span = 1.0;
  window = vec2(0.0, 1.0);
  root = REAL(-1.0);
  certain = true;
  int band = (q / uBandRows) * BAND_WINDOWS;
  vec4 wholeTexel = FETCH(uBandWindow, band * uImageSize.x + p);
  vec2 whole = wholeTexel.xy;
  decided = 0;
  decidedTexel = vec4(0.0);
  isolatedDelta = 0.0;
  // A deep band (core/column_bands.h): windows 1, 2, .., 0 in turn, the run that holds its
  // surface and the windows past it, each searched where the ones before hold no root, for certain.
  bool deepBand = DEEP_BANDS == 1 && wholeTexel.w > 0.0;
  if (!deepBand && !(whole.x < whole.y && clip.x < whole.y && whole.x < clip.y)) return false; // misses the window
  // The whole and its halves: the first three windows (the others are a deep band's).
  int windows = deepBand ? BAND_WINDOWS : (LOCAL_BOUNDS == 1 ? 3 : 1);
  for (int step = deepBand ? 0 : HALVES_FIRST; step < windows; ++step) {
    int i = deepBand ? (step == BAND_WINDOWS - 1 ? 0 : step + 1) : step;
    int column = (band + i) * uImageSize.x + p;
    vec4 texel = FETCH(uBandWindow, column);
    vec2 here = texel.xy;
    vec2 local = clamp((clip - here.x) / (here.y - here.x), 0.0, 1.0);
    if (!(here.x < here.y && local.x < local.y)) continue; // not in this half: the other decides
    contractCertified(uT, uBound, uBandN, 0, 0, column, q, uBoundUnit, c, cv, bound);
#if CONTRACTION_ONLY
    contractionOnly(c, cv, sumOf(bound));
    return false;
#endif
    window = here;
    span = here.y - here.x;
    decided = column;
    decidedTexel = texel;
    // In a deep band's window an isolated root is pinned to ISOLATED_SHARE of the window: float
    // resolves its position to ~1e-7 of the window, which zoomed in can be more or less than a
    // quarter pixel. Isolated, it is the first root for certain; deepNormalCertain takes its
    // normal's bound over the width the root is known to (within).
    // Its tolerance at most a quarter of that, so that the root the finder stops at is within it.
    REAL next, within;
    bool deep = DEEP_BANDS == 1 && texel.w > 0.0;
    float tolerance = deep ? min(uTolerance / span, 0.25 * ISOLATED_SHARE) : uTolerance / span;
    root = certifiedFirstRootWidths(c, REAL(local.x), REAL(local.y), bound, REAL(tolerance), REAL(delta / span),
                                    REAL(deep ? ISOLATED_SHARE : delta / span), uMaxSteps, certain, next, within);
    isolatedDelta = float(within);
    if (!deepBand && i == 0 ? certain : !certain || root >= REAL(0.0)) break; // decided, or a part could not
    // Here the whole window left the ray uncertain, or the left half holds no root, for certain.
    // After the whole, such rays keep depths of their own, 0.125 with a root and 0.875 without
    // (shade.frag's test passes below 0.5), which GpuRenderer::countHalves counts: they cost the
    // GPU a second or third contraction and search, and where fp64 is as fast as float, auto
    // weighs them as it weighs the CPU's repairs (CertifiedFramePlan::endFrame). With HALVES_FIRST the
    // right half is the ordinary cost, and no ray keeps those depths.
    if (HALVES_FIRST == 0) {
      rootDepth = 0.125;
      missDepth = 0.875;
    }
  }
  return true;
}
#endif

#if CERTIFIED && !REAL_IS_DOUBLE && DEEP_BANDS
// A deep band's root: its own ∇g (deepNormalCertain), certain or marked, written as a repaired
// ray's is (REPAIRED_OFFSET + w, ∂g/∂u, ∂g/∂w, ∂g/∂v), so that shade.frag takes it as it stands
// (GpuRenderer::repair reads y = 1 and y = 2 as marks only where x < REPAIRED_OFFSET).
void writeDeepRoot(int decided, int q, vec3 at, REAL root, float span, float isolatedDelta, REAL c[MAX_COEFFS],
                   BOUND(bound), vec4 decidedTexel, float rootDepth) {
  vec3 g;
  // Not certain: the whole ray to the CPU (its root in double-double, then the normal there).
  // Why not the normal alone at this root: it is pinned to ISOLATED_SHARE of its window, which
  // zoomed in can be more than δ, and near a node the formula's normal turns within that
  // (tests/deep_zoom_test.cpp counts such normals).
  if (!deepNormalCertain(decided, q, at, root, span, isolatedDelta, c, bound, decidedTexel.z, decidedTexel.w, g)) {
    markUncertain();
    return;
  }
  outRoot = vec4(float(REPAIRED_OFFSET) + at.z, g.x, g.z, g.y);
  gl_FragDepth = rootDepth;
}
#endif

// The pixel's clip interval, within its screen tile's root range (uTileRange).
vec2 rayInterval(int p, int q, float u, float v) {
  vec2 range = FETCH(uTileRange, (q / uTileSize) * uTileColumns + p / uTileSize).xy;
  vec2 clip = pixelClipInterval(p, q, u, v);
  return vec2(max(clip.x, range.x), min(clip.y, range.y));
}

// The steps: the pixel's clip interval (within its tile's range); the ray's coefficients and
// first root (certified double, certified float over the band's windows, or the plain finder);
// an uncertain ray marked; a root's w and the derivatives for the normal, whose certainty
// certified double and deep bands check.
void main() {
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  outRoot = vec4(-1.0, 0.0, 0.0, 0.0);
  gl_FragDepth = 1.0;
  vec2 clip = rayInterval(p, q, u, v);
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
  float delta = uPositionWorld / length(farPoint(u, v) - nearPoint(u, v));
#if REAL_IS_DOUBLE
  contractBoth(uT, p, q, c, cv);
  boundContract(uBound, 0, p, q, uBoundUnit, bound);
#if CONTRACTION_ONLY
  contractionOnly(c, cv, sumOf(bound));
  return;
#endif
  float span = 1.0; // a width in w is span times the width in w'
  REAL root = certifiedFirstRoot(c, REAL(clip.x), REAL(clip.y), bound, REAL(uTolerance), REAL(delta), uMaxSteps,
                                 certain);
#else
  float span;
  REAL root;
  int decided;        // the window that decided the ray (uBandWindow's texel)
  vec4 decidedTexel;
  float isolatedDelta;
  if (!bandWindowsRoot(p, q, clip, delta, c, cv, bound, root, certain, window, span, decided, decidedTexel,
                       isolatedDelta, rootDepth, missDepth))
    return;
#endif
  if (!certain) {
    markUncertain();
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
  // depth (max |T'| of the column), left a third of the default views' rays to the CPU: float's
  // normals stay uncertified below kFormulaNormalsFrom (tests/normal_test.cpp bounds their
  // angle), and from it come from the formula (NORMALS_FROM_FORMULA, below).
  if (!normalCertainWithoutU(frustumJacobian(u, v, high), gv, gw, gradientError(c, bound))) {
    markUncertain();
    return;
  }
#endif
#if CERTIFIED && !REAL_IS_DOUBLE && DEEP_BANDS
  if (decidedTexel.w > 0.0) {
    writeDeepRoot(decided, q, vec3(u, v, high), root, span, isolatedDelta, c, bound, decidedTexel, rootDepth);
    return;
  }
#endif
#if CERTIFIED && !REAL_IS_DOUBLE && NORMALS_FROM_FORMULA
  // High degrees (GpuRenderer, kFormulaNormalsFrom): shade.frag's ∂g/∂u from the column's T' in
  // float is not certain, and its rounding grows with the degree (its T' carries the frustum's
  // far values); the root is certain, so the CPU takes the normal from the formula.
  markNormalWanted(high);
  return;
#endif
  outRoot = vec4(high, REAL_IS_DOUBLE == 1 ? float(w - REAL(high)) : 0.0, gw, gv);
  gl_FragDepth = rootDepth;
}
