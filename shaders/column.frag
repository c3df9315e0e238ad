// Pass 1, per image column p: T_pjk = Σ_i M_pi g_ijk and T'_pjk = Σ_i M'_pi g_ijk
// (ALGORITHM.md §4: the separable contraction, (d+1)^3 per column, shared by the column).
// Output texel (x = j (d+1) + k, y = p) = (T_pjk, T'_pjk).
uniform sampler2D uG;  // R32F: texel (k, i (d+1) + j) = g_ijk
uniform sampler2D uM;  // RG32F: texel (i, p) = (B_i(u_p), B_i'(u_p))
uniform int uDegree;

layout(location = 0) out vec2 outT;

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  int n = uDegree + 1;
  int j = texel.x / n;
  int k = texel.x - j * n;
  int p = texel.y;
  vec2 t = vec2(0.0);
  for (int i = 0; i < n; ++i) t += texelFetch(uM, ivec2(i, p), 0).rg * texelFetch(uG, ivec2(k, i * n + j), 0).r;
  outT = t;
}
