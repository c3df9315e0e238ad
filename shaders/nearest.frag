// Several opaque surfaces (RenderRequest::surfaces, every opacity 1, no intersection lines):
// only the nearest crossing is drawn, so this pass is root.frag once per surface s = 0, 1, ..,
// each pass over the clip outline reading the nearest root of surfaces 0..s-1 (the previous
// pass's targets, ping-pong) and searching surface s only in front of it. shade.frag (NEAREST)
// then shades the winner with its own surface's T' and material. CPU twin: the same merge in
// render/cpu/cpu_layers.cpp, where every surface is opaque.
// Why passes and not composite.frag's one: llvmpipe runs a fragment shader on 8 pixels at once
// and executes every instruction any of them needs, so in one pass every pixel paid for the
// shading; here the depth mask skips the pixels without a root, as on the first-root path.
// Ties: surface s wins only where it is nearer by more than CROSSING_TIE, so crossings closer
// than that go to scene order, as in composite.frag. Depth: 0.25 where any pass was not
// certain (marks.frag's query; the CPU's certified compositing redoes the pixel whole), else 0
// where there is a root (shade.frag's mask), 1 elsewhere (the clear value).
uniform TEXEL_BUFFER uT;        // column.frag's T of every surface, surface s from texel s uSurfaceTexels
                                // (BANDED_LAYERS: the banded columns', lib/band_halves.glsl)
uniform int uSurfaceTexels;     // W (d+1) KP
uniform int uSurface;           // s
uniform sampler2D uPrevious;    // the previous pass's outRoot (before pass 0: no root)
uniform sampler2D uPreviousWho; // the previous pass's outWho
uniform float uTolerance;
uniform float uPositionWidth; // δ in w
uniform int uMaxSteps;
uniform FLOAT_BUFFER uBound; // surface s's B from texel s uBoundTexels on (root.frag's uBound)
uniform int uBoundTexels;     // texels of one surface's B (GpuRenderer::boundFloats / 4)
uniform vec2 uBoundUnit;      // surface s's units of the start bounds (root.frag's)

layout(location = 0) out vec4 outRoot; // as root.frag's: (w, low part of w, ∂g/∂w, ∂g/∂v); w = -1: none
layout(location = 1) out vec4 outWho;  // (the nearest root's surface, 1 where any pass was not certain)

void main() {
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  ivec2 here = ivec2(gl_FragCoord.xy);
  vec4 previous = texelFetch(uPrevious, here, 0);
  outRoot = previous;
  outWho = texelFetch(uPreviousWho, here, 0);
  bool before = previous.x >= 0.0;
  vec2 clip = pixelClipInterval(p, q, u, v);
  // Behind an opaque crossing nothing is drawn; 2δ further, as a crossing found there may truly be
  // in front (both are certain within δ; the tie test below marks those).
  if (before) clip.y = min(clip.y, previous.x + 2.0 * uPositionWidth);
  if (clip.x < clip.y) {
    REAL c[MAX_COEFFS];
    REAL cv[MAX_COEFFS];
    bool certain = true;
#if BANDED_LAYERS
    // Certified float: over the band window's halves of the surface's banded columns
    // (lib/band_halves.glsl); the derivatives from the half that holds the root.
    float next;
    vec2 window;
    REAL root = REAL(halvesCrossing(uT, uBound, uSurface, uSurface * uBoundTexels, p, q, uBoundUnit, clip.x, clip.y,
                                    uTolerance, uPositionWidth, uMaxSteps, certain, next, c, cv, window));
    float span = window.y - window.x;
    REAL local = (root - REAL(window.x)) / REAL(span);
#else
    contractBothFrom(uT, uSurface * uSurfaceTexels, p, q, c, cv);
    BOUND(bound);
    boundContract(uBound, uSurface * uBoundTexels, p, q, uBoundUnit, bound);
    REAL root = certifiedFirstRoot(c, REAL(clip.x), REAL(clip.y), bound, REAL(uTolerance), REAL(uPositionWidth),
                                   uMaxSteps, certain);
    const float span = 1.0;
    REAL local = root;
#endif
    if (!certain) outWho.y = 1.0;
    // The tie rule on certain crossings, each within δ of the true one: a gap within 2δ of
    // CROSSING_TIE could go either way.
    if (root >= REAL(0.0) && before && abs(previous.x - float(root) - CROSSING_TIE) <= 2.0 * uPositionWidth)
      outWho.y = 1.0;
    if (root >= REAL(0.0) && (!before || float(root) < previous.x - CROSSING_TIE)) {
      float high = float(root);
      outRoot = vec4(high, REAL_IS_DOUBLE == 1 ? float(root - REAL(high)) : 0.0,
                     float(evaluateBernsteinDerivative(c, local)) / span, float(evaluateBernstein(cv, local)));
      outWho.x = float(uSurface);
    }
  }
  gl_FragDepth = outWho.y > 0.0 ? 0.25 : outRoot.x >= 0.0 ? 0.0 : 1.0;
}
