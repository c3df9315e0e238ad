// Compositing, per pixel (p, q) whose ray can meet the clip volume (drawn over its outline): all
// crossings of SURFACES surfaces along the ray, in order, each shaded with its own surface's
// material and exact normal, blended front to back (CPU twin: src/render/cpu/cpu_layers.cpp).
// Each surface s keeps its next crossing w_s, found by the certified finder from where the
// previous one's bracket ended (certifiedFirstRootNext's next), so the crossings of all
// surfaces merge by w lazily (they share the frustum map, hence w along the ray): the nearest is
// shaded and blended, then only its surface searches on. Blending, premultiplied:
//   C += (1 − A) α c,  A += (1 − A) α,
// exact order-independent transparency since the crossings come sorted; it stops after
// uLayers crossings or once A > OPAQUE_ENOUGH (ROOT_LAYERS: runs on for the roots AOV).
// A pixel any of whose decisions is not certain is marked (CERTIFIED), and the CPU's certified
// trace redoes it whole (GpuRenderer::repairComposite).
uniform TEXEL_BUFFER uT;      // column.frag's T of every surface, surface s from texel s uSurfaceTexels
uniform TEXEL_BUFFER uTPrime; // T' likewise
uniform int uSurfaceTexels;   // W (d+1) KP
uniform float uTolerance;
uniform float uPositionWidth; // δ in w
uniform int uMaxSteps;
uniform int uLayers;
uniform float uOpacity[SURFACES];
uniform Material uFronts[SURFACES];
uniform Material uBacks[SURFACES];
uniform vec4 uBackground;
uniform int uLines; // 1: intersection lines (ink where another surface's crossing is within a pixel)
// The certified bounds (root.frag): B_pjk of surface s from texel s uBoundTexels on, and the
// units of its ray's start bounds.
uniform FLOAT_BUFFER uBound;
uniform int uBoundTexels; // texels of one surface's B (GpuRenderer::boundFloats / 4)
uniform vec2 uBoundUnit[SURFACES];
#if ROOT_LAYERS
uniform int uLayerGroup; // this pass writes crossings 8 g .. 8 g + 7
layout(location = 0) out vec4 outRoots[4]; // (Z_k, S_k, Z_k+1, S_k+1): distance along the ray, surface; NaN past the last
layout(location = 4) out vec4 outMark;
#else
layout(location = 0) out vec4 outColor;
#if SURFACE_BUFFERS
layout(location = 1) out vec4 outPosition; // the nearest crossing: world position, depth; depth < 0: miss
layout(location = 2) out vec4 outNormal;
layout(location = 3) out vec4 outMark; // x = 1 where a decision was not certain
#else
layout(location = 1) out vec4 outMark;
#endif
#endif

#if BANDED_LAYERS
// Certified float: surface s's first crossing in [from, hi] over its band window's halves
// (lib/band_halves.glsl); T' is the column's, unbanded, from texel s uSurfaceTexels.
float nextCrossing(int s, int p, int q, float from, float hi, inout bool certain, out float next) {
  REAL c[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
  vec2 here;
  return halvesCrossing(uT, uBound, s, s * uBoundTexels, p, q, uBoundUnit[s], from, hi, uTolerance, uPositionWidth,
                        uMaxSteps, certain, next, c, cv, here);
}

// ∇f at surface s's crossing w (world space): ∂g/∂w and ∂g/∂v from the half that holds w, ∂g/∂u
// from the column's T' with N.
vec3 gradientAt(int s, int p, int q, float u, float v, float w) {
  int column = bandColumn(p, q, 1);
  vec2 here = FETCH(uBandWindow, s * uWindowTexels + column).xy;
  if (!(w <= here.y)) {
    column = bandColumn(p, q, 2);
    here = FETCH(uBandWindow, s * uWindowTexels + column).xy;
  }
  float span = here.y - here.x;
  REAL c[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
  REAL cu[MAX_COEFFS];
  BOUND(bound);
  contractCertified(uT, uBound, uBandN, s * uBandTexels, s * uBoundTexels, column, q, uBoundUnit[s], c, cv, bound);
  contractFrom(uTPrime, s * uSurfaceTexels, p, q, cu);
  REAL local = REAL((w - here.x) / span);
  vec3 g = vec3(float(evaluateBernstein(cu, REAL(w))), float(evaluateBernstein(cv, local)),
                float(evaluateBernsteinDerivative(c, local)) / span);
  return inverse(transpose(frustumJacobian(u, v, w))) * g;
}
#else
// Surface s's first crossing in [from, hi]: w (or -1) and where its next search starts.
float nextCrossing(int s, int p, int q, float from, float hi, inout bool certain, out float next) {
  REAL c[MAX_COEFFS];
  contractFrom(uT, s * uSurfaceTexels, p, q, c);
  bool sure;
  REAL nextReal;
  BOUND(bound);
  boundContract(uBound, s * uBoundTexels, p, q, uBoundUnit[s], bound);
  REAL w = certifiedFirstRootNext(c, REAL(from), REAL(hi), bound, REAL(uTolerance),
                                  REAL(uPositionWidth), uMaxSteps, sure, nextReal);
  certain = certain && sure;
  next = max(float(nextReal), float(w) + uTolerance);
  return float(w);
}

// ∇f at surface s's crossing w (world space), from its ray coefficients with M', N'.
vec3 gradientAt(int s, int p, int q, float u, float v, float w) {
  REAL c[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
  REAL cu[MAX_COEFFS];
  contractBothFrom(uT, s * uSurfaceTexels, p, q, c, cv);
  contractFrom(uTPrime, s * uSurfaceTexels, p, q, cu);
  REAL root = REAL(w);
  vec3 g = vec3(float(evaluateBernstein(cu, root)), float(evaluateBernstein(cv, root)),
                float(evaluateBernsteinDerivative(c, root)));
  return inverse(transpose(frustumJacobian(u, v, w))) * g;
}
#endif

// A pixel's footprint along the ray, in w, at depth `depth`: kLinePixels pixels (LINE_PIXELS).
float lineWidthInW(float u, float v, float depth) {
  float pixel = 2.0 * uNearHalf.y / float(uImageSize.y) * (uPerspective == 1 ? depth / uNearFar.x : 1.0);
  return LINE_PIXELS * pixel / length(farPoint(u, v) - nearPoint(u, v));
}

// llvmpipe inlines every call (each call site is a copy of the finder to compile), and runs
// code in a loop body far slower than outside loops, so each surface's first crossing is found
// before the loop. The loop takes the nearest crossing, blends it and searches on in its
// surface.
// Each surface's first crossing, in a loop of constant length: unrolled, a copy of the finder
// per surface, outside main's loop over the layers (see above).
// Behind an opaque surface's first crossing nothing is drawn, so the later surfaces search only
// up to it (the colour pass; the crossings pass wants them all). (Scenes whose surfaces are
// all opaque, without lines, take nearest.frag's passes instead.)
void firstCrossings(int p, int q, float u, float v, vec2 clip, inout bool certain, out float w[SURFACES],
                    out float next[SURFACES]) {
  float limit = clip.y;
  for (int s = 0; s < SURFACES; ++s) {
    w[s] = -1.0;
    next[s] = clip.y;
    if (clip.x < limit) w[s] = nextCrossing(s, p, q, clip.x, limit, certain, next[s]);
#if !ROOT_LAYERS
    // (With lines, a pixel further: a crossing just behind still draws the line in front.)
    // (And 2δ further: each certain crossing is within δ of the true one, so one found up to 2δ
    // behind may truly be in front; the tie test in nearestCrossing marks those.)
    float margin = uLines == 1 && w[s] >= 0.0 ? 2.0 * lineWidthInW(u, v, length(worldFromFrustum(u, v, w[s]) - uEye)) : 0.0;
    if (w[s] >= 0.0 && uOpacity[s] >= 1.0) limit = min(limit, w[s] + margin + 2.0 * uPositionWidth);
#endif
  }
}

// The surface whose crossing is nearest (-1: none left); ties within CROSSING_TIE go by scene
// order. Which crossing is nearer, by more than the tie, is decided on certain crossings, each
// within δ of the true one: a gap within 2δ of CROSSING_TIE could go either way (uncertain).
int nearestCrossing(float w[SURFACES], inout bool certain) {
  int nearest = -1;
  for (int i = 0; i < SURFACES; ++i)
    if (w[i] >= 0.0 && (nearest < 0 || w[i] < w[nearest] - CROSSING_TIE)) nearest = i; // ties: scene order
  if (nearest < 0) return -1;
  for (int i = 0; i < SURFACES; ++i)
    if (i != nearest && w[i] >= 0.0 && abs(abs(w[i] - w[nearest]) - CROSSING_TIE) <= 2.0 * uPositionWidth)
      certain = false;
  return nearest;
}

// A point's depth (the distance from the eye, or along the view in orthographic), and the
// direction to the eye.
float depthFromEye(vec3 position, out vec3 toEye) {
  if (uPerspective == 1) {
    float depth = length(position - uEye);
    toEye = (uEye - position) / depth;
    return depth;
  }
  toEye = -uForward;
  return dot(position - uEye, uForward);
}

void main() {
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  vec2 clip = pixelClipInterval(p, q, u, v);
  bool certain = true;
  float w[SURFACES];
  float next[SURFACES];
  vec3 color = vec3(0.0);
  float alpha = 0.0;
#if ROOT_LAYERS
  float roots[16];
  for (int k = 0; k < 16; ++k) roots[k] = uintBitsToFloat(0x7fc00000u); // NaN
#elif SURFACE_BUFFERS
  outPosition = vec4(0.0, 0.0, 0.0, -1.0);
  outNormal = vec4(0.0);
#endif
  firstCrossings(p, q, u, v, clip, certain, w, next);
  int k = 0; // crossings taken
  for (int step = 0; step < MAX_LAYERS; ++step) {
    if (k >= uLayers) break;
    int nearest = nearestCrossing(w, certain);
    if (nearest < 0) break;
    float hit = w[nearest];
    vec3 position = worldFromFrustum(u, v, hit);
    vec3 toEye;
    float depth = depthFromEye(position, toEye);
#if ROOT_LAYERS
    int slot = k - 8 * uLayerGroup;
    if (slot >= 0 && slot < 8) {
      roots[2 * slot] = depth;
      roots[2 * slot + 1] = float(nearest);
    }
    ++k;
    if (k >= 8 * uLayerGroup + 8 || k >= uLayers) break;
#else
    if (uLines == 1 && alpha <= OPAQUE_ENOUGH) {
      float width = lineWidthInW(u, v, depth);
      bool meets = false;
      for (int i = 0; i < SURFACES; ++i) {
        meets = meets || (i != nearest && w[i] >= 0.0 && w[i] - hit < width);
        // Likewise the line's edge: a gap within 2δ of its width.
        if (i != nearest && w[i] >= 0.0 && abs(w[i] - hit - width) <= 2.0 * uPositionWidth) certain = false;
      }
      if (meets) alpha += (1.0 - alpha) * LINE_INK; // ink (black) in front of the crossing
    }
    vec3 gradient = gradientAt(nearest, p, q, u, v, hit);
    float opacity = uOpacity[nearest];
    color += (1.0 - alpha) * opacity * shadeHitWith(gradient, toEye, position, dot(position - uEye, uForward),
                                                         uFronts[nearest], uBacks[nearest]);
    alpha += (1.0 - alpha) * opacity;
#if SURFACE_BUFFERS
    if (k == 0) {
      bool back;
      outPosition = vec4(position, depth);
      outNormal = vec4(facingNormal(gradient, toEye, back), 1.0);
    }
#endif
    ++k;
    if (alpha > OPAQUE_ENOUGH || k >= uLayers) break; // no search for a crossing that is not drawn
#endif
    int s = nearest;
    float from = next[s];
    w[s] = -1.0;
    if (from < clip.y) w[s] = nextCrossing(s, p, q, from, clip.y, certain, next[s]);
  }
#if ROOT_LAYERS
  for (int i = 0; i < 4; ++i) outRoots[i] = vec4(roots[4 * i], roots[4 * i + 1], roots[4 * i + 2], roots[4 * i + 3]);
#else
  outColor = vec4(color + (1.0 - alpha) * uBackground.rgb, alpha + (1.0 - alpha) * uBackground.a);
#endif
  outMark = vec4(certain ? 0.0 : 1.0, 0.0, 0.0, 0.0);
}
