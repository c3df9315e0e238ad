// Pass 2, per pixel (p, q): the ray polynomial r(w) = Σ c_k B_k(w), c_k = Σ_j N_qj T_pjk,
// its first root in the clip interval, the exact normal from the Bernstein form, shading.
// The shader never sees f: everything comes from G through T (column.frag).
uniform sampler2D uT;       // RGBA32F from column.frag: texel (j KP + m, p) = T_pj(PACK m ..), packed
uniform sampler2D uTPrime;  // the same for T' (M' in place of M)
uniform sampler2D uN;  // RGBA32F: texel (j, q) = B_j(v_q), B_j'(v_q) as hi/lo pairs
uniform int uDegree;
uniform ivec2 uImageSize;
uniform vec4 uBackground;
uniform float uTolerance;    // root width in w
uniform float uZeroRelative; // |c| below this times max|c| counts as zero
uniform int uMaxSteps;

layout(location = 0) out vec4 outColor;
#if SURFACE_BUFFERS
layout(location = 1) out vec4 outPosition; // world position, depth along the ray; depth < 0: miss
layout(location = 2) out vec4 outNormal;   // world unit normal facing the viewer
#endif

void miss() {
  outColor = uBackground;
#if SURFACE_BUFFERS
  outPosition = vec4(0.0, 0.0, 0.0, -1.0);
  outNormal = vec4(0.0);
#endif
}

// c_k = Σ_j b_j X_pjk for the packed texture X (T or T') and weights b_j.
void contract(sampler2D coefficients, int p, int q, int channel, int n, out REAL c[MAX_COEFFS]) {
  for (int k = 0; k < MAX_COEFFS; ++k) c[k] = REAL(0.0);
  int kp = (n + PACK - 1) / PACK;
  for (int j = 0; j < n; ++j) {
    vec4 basis = texelFetch(uN, ivec2(j, q), 0);
    REAL b = channel == 0 ? basisValue(basis) : basisDerivative(basis);
    for (int m = 0; m < kp; ++m) {
      vec4 t = texelFetch(coefficients, ivec2(j * kp + m, p), 0);
      for (int s = 0; s < PACK; ++s) c[PACK * m + s] += b * unpack(t, s);
    }
  }
}

// c_k = Σ_j N_qj T_pjk and cv_k = Σ_j N'_qj T_pjk in one pass over the texels of T: a hit
// needs both. In double (two coefficients per texel) the second pass over T cost more than
// cv's multiply-adds on every ray (Sarti's dodecic at 512x512 on llvmpipe: 144 -> 107 ms); in
// float it does not pay, as most rays miss.
void contractBoth(int p, int q, int n, out REAL c[MAX_COEFFS], out REAL cv[MAX_COEFFS]) {
  for (int k = 0; k < MAX_COEFFS; ++k) { c[k] = REAL(0.0); cv[k] = REAL(0.0); }
  int kp = (n + PACK - 1) / PACK;
  for (int j = 0; j < n; ++j) {
    vec4 basis = texelFetch(uN, ivec2(j, q), 0);
    REAL b = basisValue(basis), bv = basisDerivative(basis);
    for (int m = 0; m < kp; ++m) {
      vec4 t = texelFetch(uT, ivec2(j * kp + m, p), 0);
      for (int s = 0; s < PACK; ++s) {
        REAL x = unpack(t, s);
        c[PACK * m + s] += b * x;
        cv[PACK * m + s] += bv * x;
      }
    }
  }
}

void main() {
  int p = int(gl_FragCoord.x);
  int q = uImageSize.y - 1 - int(gl_FragCoord.y); // image rows from the top
  float u = (float(p) + 0.5) / float(uImageSize.x);
  float v = (float(q) + 0.5) / float(uImageSize.y);
  vec2 clip = clipInterval(u, v);
  if (!(clip.x < clip.y)) { miss(); return; }

  int d = FIXED_DEGREE == 1 ? MAX_DEGREE : uDegree;
  int n = d + 1;
  REAL c[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
#if REAL_IS_DOUBLE
  contractBoth(p, q, n, c, cv);
#else
  contract(uT, p, q, 0, n, c);
#endif
  REAL root = firstRoot(c, d, REAL(clip.x), REAL(clip.y), REAL(uTolerance), REAL(uZeroRelative), uMaxSteps);
  if (root < REAL(0.0)) { miss(); return; }
  float w = float(root);

  // ∇g: ∂/∂w from c; ∂/∂u and ∂/∂v from the ray coefficients of the same contraction with
  // M' (in T') and N': cu_k = Σ_j N_qj T'_pjk, cv_k = Σ_j N'_qj T_pjk.
  REAL cu[MAX_COEFFS];
  contract(uTPrime, p, q, 0, n, cu);
#if !REAL_IS_DOUBLE
  contract(uT, p, q, 1, n, cv);
#endif
  float gu = float(evaluateBernstein(cu, d, root));
  float gv = float(evaluateBernstein(cv, d, root));
  float gw = float(evaluateBernsteinDerivative(c, d, root));
  vec3 gradient = inverse(transpose(frustumJacobian(u, v, w))) * vec3(gu, gv, gw);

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
  outColor = vec4(shadeHit(gradient, toEye), 1.0);
#if SURFACE_BUFFERS
  bool back;
  outPosition = vec4(position, depth);
  outNormal = vec4(facingNormal(gradient, toEye, back), 1.0);
#endif
}
