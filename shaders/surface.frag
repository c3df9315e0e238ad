// Pass 2, per pixel (p, q): the ray polynomial r(w) = Σ c_k B_k(w), c_k = Σ_j N_qj T_pjk,
// its first root in the clip interval, the exact normal from the Bernstein form, shading.
// The shader never sees f: everything comes from G through T (column.frag).
uniform sampler2D uT;  // RG32F from column.frag: texel (j (d+1) + k, p) = (T_pjk, T'_pjk)
uniform sampler2D uN;  // RG32F: texel (j, q) = (B_j(v_q), B_j'(v_q))
uniform int uDegree;
uniform ivec2 uImageSize;
uniform vec4 uBackground;
uniform float uTolerance;    // root width in w
uniform float uZeroRelative; // |c| below this times max|c| counts as zero
uniform int uMaxSteps;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition; // world position, depth along the ray; depth < 0: miss
layout(location = 2) out vec4 outNormal;   // world unit normal facing the viewer

void miss() {
  outColor = uBackground;
  outPosition = vec4(0.0, 0.0, 0.0, -1.0);
  outNormal = vec4(0.0);
}

void main() {
  int p = int(gl_FragCoord.x);
  int q = uImageSize.y - 1 - int(gl_FragCoord.y); // image rows from the top
  float u = (float(p) + 0.5) / float(uImageSize.x);
  float v = (float(q) + 0.5) / float(uImageSize.y);
  vec2 clip = clipInterval(u, v);
  if (!(clip.x < clip.y)) { miss(); return; }

  int d = uDegree;
  int n = d + 1;
  float c[MAX_COEFFS];
  for (int k = 0; k < MAX_COEFFS; ++k) c[k] = 0.0;
  for (int j = 0; j < n; ++j) {
    float nj = texelFetch(uN, ivec2(j, q), 0).r;
    for (int k = 0; k < n; ++k) c[k] += nj * texelFetch(uT, ivec2(j * n + k, p), 0).r;
  }
  float w = firstRoot(c, d, clip.x, clip.y, uTolerance, uZeroRelative, uMaxSteps);
  if (w < 0.0) { miss(); return; }

  // ∇g: ∂/∂w from c; ∂/∂u and ∂/∂v from the ray coefficients of the same contraction with
  // M' (in T') and N': cu_k = Σ_j N_qj T'_pjk, cv_k = Σ_j N'_qj T_pjk.
  float cu[MAX_COEFFS];
  float cv[MAX_COEFFS];
  for (int k = 0; k < MAX_COEFFS; ++k) { cu[k] = 0.0; cv[k] = 0.0; }
  for (int j = 0; j < n; ++j) {
    vec2 nj = texelFetch(uN, ivec2(j, q), 0).rg;
    for (int k = 0; k < n; ++k) {
      vec2 t = texelFetch(uT, ivec2(j * n + k, p), 0).rg;
      cu[k] += nj.r * t.g;
      cv[k] += nj.g * t.r;
    }
  }
  float gu = evaluateBernstein(cu, d, w);
  float gv = evaluateBernstein(cv, d, w);
  float gw = evaluateBernsteinDerivative(c, d, w);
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
  bool back;
  outColor = vec4(shadeHit(gradient, toEye), 1.0);
  outPosition = vec4(position, depth);
  outNormal = vec4(facingNormal(gradient, toEye, back), 1.0);
}
