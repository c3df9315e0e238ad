// The per-pixel contraction of pass 2 (docs/method.md §4): c_k = Σ_j b_j X_pjk for a texture X
// written by column.frag (T or T') and weights b_j = N_qj or N'_qj (the texture uN).
// (d+1)^2 multiply-adds. X and N are buffer textures (why: gl/objects.h, BufferTexture):
// texel p (d+1) KP + j KP + m of X holds k = PACK m .. PACK m + PACK - 1 of X_pj.
uniform TEXEL_BUFFER uN;  // texel q (d+1) + j = B_j(v_q), B_j'(v_q)

// c_k = Σ_j N_qj X_pjk, X's texels from `offset` on (composite.frag: one surface's T of several).
void contractFrom(TEXEL_BUFFER coefficients, int offset, int p, int q, out REAL c[MAX_COEFFS]) {
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) c[k] = REAL(0.0);
  for (int k = UNROLL; k < MAX_COEFFS; ++k) c[k] = REAL(0.0);
  const int n = MAX_DEGREE + 1;
  const int kp = KP; // texels per row of d + 1 coefficients (from the renderer: texelsPerRow)
  int row = offset + p * n * kp;
  for (int j = 0; j < n; ++j) {
    TEXEL basis = FETCH(uN, q * n + j);
    REAL b = basisValue(basis);
    for (int m = 0; m < kp; ++m) {
      TEXEL t = FETCH(coefficients, row + j * kp + m);
      for (int s = 0; s < PACK; ++s) c[PACK * m + s] += b * unpack(t, s);
    }
  }
}

// c with the weights N_qj and cv with N'_qj in one pass over the texels of X: in double (two
// coefficients per texel) a second pass over T cost more than cv's multiply-adds on every ray.
void contractBothFrom(TEXEL_BUFFER coefficients, int offset, int p, int q, out REAL c[MAX_COEFFS],
                      out REAL cv[MAX_COEFFS]) {
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) { c[k] = REAL(0.0); cv[k] = REAL(0.0); }
  for (int k = UNROLL; k < MAX_COEFFS; ++k) { c[k] = REAL(0.0); cv[k] = REAL(0.0); }
  const int n = MAX_DEGREE + 1;
  const int kp = KP; // texels per row of d + 1 coefficients (from the renderer: texelsPerRow)
  int row = offset + p * n * kp;
  for (int j = 0; j < n; ++j) {
    TEXEL basis = FETCH(uN, q * n + j);
    REAL b = basisValue(basis), bv = basisDerivative(basis);
    for (int m = 0; m < kp; ++m) {
      TEXEL t = FETCH(coefficients, row + j * kp + m);
      for (int s = 0; s < PACK; ++s) {
        REAL x = unpack(t, s);
        c[PACK * m + s] += b * x;
        cv[PACK * m + s] += bv * x;
      }
    }
  }
}

#if LOCAL_BOUNDS
// E_k from A_k and the scale: unit.x A_k + unit.y S, at least 1e-30 (float's range).
float boundOf(float ak, vec2 unit, float scale) { return max(unit.x * ak + unit.y * scale, 1e-30); }
#endif

// The certified finder's start bounds (root.frag, nearest.frag, composite.frag; the bound
// kinds: lib/certified_root.glsl): E_k = unit.x a_k + unit.y max_k a_k with
// a_k = Σ_j N_qj B_pjk, B_pjk = Σ_i M_pi |g_ijk|; unit.x: the contraction's rounding
// (2d + 12) u, unit.y: the CPU stage's error ρ relative to the ray's scale max_k a_k
// (shaders/README.md, "Certified float"). Summed in float in both precisions (relative
// (d + 1) 2^-24, inside the unit's 1e-5 margin); at least 1e-30, where float underflows.
// One surface's B from texel `offset` on (GpuRenderer::computeBound): LOCAL_BOUNDS 1, texel
// offset + (p (d+1) + j) KB + m holds B_pjk for k = 4m .. 4m+3, KB = ceil((d+1)/4); else one
// bound for all, (unit.x + unit.y) Σ_j N_qj max_k B_pjk (at least max_k E_k), texel
// offset + p KB + m holds max_k B_pjk for j = 4m .. 4m+3.
void boundContract(FLOAT_BUFFER bound, int offset, int p, int q, vec2 unit, out BOUND(e)) {
  const int n = MAX_DEGREE + 1;
  const int kb = (n + 3) / 4;
#if LOCAL_BOUNDS
  float a[MAX_COEFFS]; // MAX_COEFFS = 4 kb in float
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) a[k] = 0.0;
  for (int k = UNROLL; k < MAX_COEFFS; ++k) a[k] = 0.0;
  for (int j = 0; j < n; ++j) {
    float b = float(basisValue(FETCH(uN, q * n + j)));
    for (int m = 0; m < kb; ++m) {
      vec4 t = FETCH(bound, offset + (p * n + j) * kb + m);
      for (int s = 0; s < 4; ++s) a[4 * m + s] += b * t[s];
    }
  }
  float scale = 0.0;
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k) scale = max(scale, a[k]);
  for (int k = UNROLL; k <= MAX_DEGREE; ++k) scale = max(scale, a[k]);
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) e[k] = k <= MAX_DEGREE ? boundOf(a[k], unit, scale) : 0.0;
  for (int k = UNROLL; k < MAX_COEFFS; ++k) e[k] = k <= MAX_DEGREE ? boundOf(a[k], unit, scale) : 0.0;
#else
  float sum = 0.0;
  for (int m = 0; m < kb; ++m) {
    vec4 b = FETCH(bound, offset + p * kb + m);
    for (int s = 0; s < 4; ++s)
      if (4 * m + s < n) sum += float(basisValue(FETCH(uN, q * n + 4 * m + s))) * b[s];
  }
  e = max((unit.x + unit.y) * sum, 1e-30);
#endif
}

#if CERTIFIED && !REAL_IS_DOUBLE
// Certified float: T comes from the CPU in double, by column and band of rows, restricted to
// the band in v and to the band's window in w, rounded to float (core/column_bands.h), so the
// u direction's cancellation is not in the bound and little of v's. c, cv as contractBothFrom
// with the band's local basis N^b (`basis`, uN's layout), and E_k = unit.x A_k + unit.y S with
// A_k = Σ_j N^b_qj |T_pbjk| (summed here, from the same texels) and S = Σ_j N^b_qj m^b_j
// (texel offsetB + column KB + j / 4 of `bound`); column = (3 b + i) W + p for window i of band b.
// SCALE_IN_T, where d + 1 is not a multiple of 4: m^b_j is also the first float of row j's
// padding in T (core/column_bands.h, scaleInPadding), so S comes with c as its entry d + 1
// instead of from a fetch a row (13 of the 78 fetches a ray at degree 12).
#define SCALE_IN_T ((MAX_DEGREE + 1) % 4 != 0)
void contractCertified(TEXEL_BUFFER coefficients, FLOAT_BUFFER bound, FLOAT_BUFFER basisTexture, int offset,
                       int offsetB, int column, int q, vec2 unit, out REAL c[MAX_COEFFS], out REAL cv[MAX_COEFFS],
                       out BOUND(e)) {
  float a[MAX_COEFFS];
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) { c[k] = 0.0; cv[k] = 0.0; a[k] = 0.0; }
  for (int k = UNROLL; k < MAX_COEFFS; ++k) { c[k] = 0.0; cv[k] = 0.0; a[k] = 0.0; }
  const int n = MAX_DEGREE + 1;
  const int kp = KP;
  int row = offset + column * n * kp;
  float scale = 0.0;
  for (int j = 0; j < n; ++j) {
    vec4 basis = FETCH(basisTexture, q * n + j);
    float b = basis.x, bv = basis.z;
#if !SCALE_IN_T
    scale += b * FETCH(bound, offsetB + column * kp + j / 4)[j & 3];
#endif
    for (int m = 0; m < kp; ++m) {
      vec4 t = FETCH(coefficients, row + j * kp + m);
      for (int s = 0; s < 4; ++s) {
        float x = t[s];
        c[4 * m + s] += b * x;
        cv[4 * m + s] += bv * x;
        a[4 * m + s] += b * abs(x);
      }
    }
  }
#if SCALE_IN_T
  // S summed as the coefficient after c_d, the same multiply-adds as a fetch of m^b_j a row.
  scale = c[MAX_DEGREE + 1];
  c[MAX_DEGREE + 1] = 0.0;
  cv[MAX_DEGREE + 1] = 0.0;
#endif
#if LOCAL_BOUNDS
  for (int k = 0; k < min(MAX_COEFFS, UNROLL); ++k) e[k] = k <= MAX_DEGREE ? boundOf(a[k], unit, scale) : 0.0;
  for (int k = UNROLL; k < MAX_COEFFS; ++k) e[k] = k <= MAX_DEGREE ? boundOf(a[k], unit, scale) : 0.0;
#else
  float top = 0.0;
  for (int k = 0; k <= min(MAX_DEGREE, UNROLL - 1); ++k) top = max(top, a[k]);
  for (int k = UNROLL; k <= MAX_DEGREE; ++k) top = max(top, a[k]);
  e = max(unit.x * top + unit.y * scale, 1e-30);
#endif
}
#endif

void contract(TEXEL_BUFFER coefficients, int p, int q, out REAL c[MAX_COEFFS]) { contractFrom(coefficients, 0, p, q, c); }

void contractBoth(TEXEL_BUFFER coefficients, int p, int q, out REAL c[MAX_COEFFS], out REAL cv[MAX_COEFFS]) {
  contractBothFrom(coefficients, 0, p, q, c, cv);
}
