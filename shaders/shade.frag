// Pass 3, per pixel (p, q) whose ray has a root w (root.frag; its depth mask lets only those
// through): the exact normal from the Bernstein form and two-sided shading. The other pixels
// keep the values the targets were cleared to (background, a miss).
uniform sampler2D uRoot;    // root.frag's output: (w, low part, ∂g/∂w, ∂g/∂v); repaired: (2 + w, ∂g/∂u, ..)
uniform TEXEL_BUFFER uTPrime;  // from column.frag: texel p (d+1) KP + j KP + m = T'_pj(PACK m ..)

#if CERTIFIED
uniform vec4 uBackground; // the colour target's clear value
#endif
#if NEAREST
// Several opaque surfaces (nearest.frag): the nearest root's surface picks its T' and material.
uniform sampler2D uWho;     // nearest.frag's (surface, mark)
uniform int uSurfaceTexels; // surface s's T' from texel s uSurfaceTexels
uniform Material uFronts[SURFACES];
uniform Material uBacks[SURFACES];
#endif
layout(location = 0) out vec4 outColor;
#if SURFACE_BUFFERS
layout(location = 1) out vec4 outPosition; // world position, depth along the ray; depth < 0: miss
layout(location = 2) out vec4 outNormal;   // world unit normal facing the viewer
#endif

void main() {
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  vec4 hit = texelFetch(uRoot, ivec2(gl_FragCoord.xy), 0);
#if CERTIFIED
  // An uncertain ray that the repair found to miss: the values the targets were cleared to.
  // Written, not discarded: llvmpipe tests depth after a shader that may discard, so a discard
  // anywhere in it made every pixel of the image pay for shading.
  if (hit.x < 0.0) {
    outColor = uBackground;
#if SURFACE_BUFFERS
    outPosition = vec4(0.0, 0.0, 0.0, -1.0);
    outNormal = vec4(0.0);
#endif
    return;
  }
#endif
#if NEAREST
  int surface = int(texelFetch(uWho, ivec2(gl_FragCoord.xy), 0).x);
  int offset = surface * uSurfaceTexels;
#else
  int offset = 0;
#endif
#if CERTIFIED && !NEAREST
  // A ray the CPU repaired: REPAIRED_OFFSET + w, with the whole gradient from the CPU
  // (GpuRenderer::repair), since T' comes from the G that could not decide the ray.
  bool repaired = hit.x >= float(REPAIRED_OFFSET);
#else
  bool repaired = false;
#endif
  float w = repaired ? hit.x - float(REPAIRED_OFFSET) : hit.x;
#if REAL_IS_DOUBLE
  REAL root = REAL(hit.x) + REAL(hit.y);
#else
  REAL root = REAL(hit.x); // y: the certified path's status
#endif

  // ∇g: ∂/∂w and ∂/∂v from root.frag; ∂/∂u from the ray coefficients of the same contraction
  // with M' in place of M (T'): cu_k = Σ_j N_qj T'_pjk. A repaired ray brings its own.
  float gu = hit.y;
  if (!repaired) {
    REAL cu[MAX_COEFFS];
    contractFrom(uTPrime, offset, p, q, cu);
    gu = float(evaluateBernstein(cu, root));
  }
  vec3 gradient = inverse(transpose(frustumJacobian(u, v, w))) * vec3(gu, hit.w, hit.z);

  vec3 position = worldFromFrustum(u, v, w);
  float depth;
  vec3 toEye;
  if (uPerspective == 1) {
    depth = length(position - uEye);
    toEye = (uEye - position) / depth;
  } else {
    depth = dot(position - uEye, uForward);
    toEye = -uForward;
  }
  float axial = dot(position - uEye, uForward);
#if NEAREST
  outColor = vec4(shadeHitWith(gradient, toEye, position, axial, uFronts[surface], uBacks[surface]), 1.0);
#else
  outColor = vec4(shadeHit(gradient, toEye, position, axial), 1.0);
#endif
#if SURFACE_BUFFERS
  bool back;
  outPosition = vec4(position, depth);
  outNormal = vec4(facingNormal(gradient, toEye, back), 1.0);
#endif
}
