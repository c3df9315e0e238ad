// Pass 1, per image column p: T_pjk = Σ_i M_pi g_ijk and T'_pjk = Σ_i M'_pi g_ijk
// (docs/method.md §4: the separable contraction, (d+1)^3 per column, shared by the column).
// k is packed by PACK (lib/precision.glsl): texel (x = j KP + m, y = p) holds
// k = PACK m .. PACK m + PACK - 1, KP = ceil((d+1) / PACK).
#if G_IN_BLOCK
// G in a uniform block while its (d+1)^2 KP texels of 16 bytes fit GL_MAX_UNIFORM_BLOCK_SIZE
// (GpuRenderer::coefficientsInUniformBlock; 64 KiB: degree 23 in float, 19 in double):
// vec4 (i (d+1) + j) KP + m.
layout(std140) uniform GBlock { TEXEL uGBlock[G_TEXELS]; };
TEXEL gTexel(int m, int row, int kp) { return uGBlock[row * kp + m]; }
#else
uniform TEXEL_BUFFER uG;  // buffer texture: texel (i (d+1) + j) KP + m = g_ij(PACK m ..), packed
TEXEL gTexel(int m, int row, int kp) { return FETCH(uG, row * kp + m); }
#endif
uniform TEXEL_BUFFER uM;  // buffer texture: texel p (d+1) + i = B_i(u_p), B_i'(u_p)

layout(location = 0) out TEXEL outT;       // T_pjk
layout(location = 1) out TEXEL outTPrime;  // T'_pjk

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  const int n = MAX_DEGREE + 1;
  const int kp = KP; // texels per row of d + 1 coefficients (from the renderer: texelsPerRow)
  int j = texel.x / kp;
  int m = texel.x - j * kp;
  int p = texel.y;
  REAL t[PACK];
  REAL tPrime[PACK];
  for (int s = 0; s < PACK; ++s) { t[s] = REAL(0.0); tPrime[s] = REAL(0.0); }
  for (int i = 0; i < n; ++i) {
    TEXEL basis = FETCH(uM, p * n + i);
    REAL value = basisValue(basis), derivative = basisDerivative(basis);
    TEXEL g = gTexel(m, i * n + j, kp);
    for (int s = 0; s < PACK; ++s) {
      REAL gs = unpack(g, s);
      t[s] += value * gs;
      tPrime[s] += derivative * gs;
    }
  }
#if REAL_IS_DOUBLE
  outT = pack(t[0], t[1]);
  outTPrime = pack(tPrime[0], tPrime[1]);
#else
  outT = vec4(t[0], t[1], t[2], t[3]);
  outTPrime = vec4(tPrime[0], tPrime[1], tPrime[2], tPrime[3]);
#endif
}
