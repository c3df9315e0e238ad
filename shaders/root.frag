// Pass 2, per pixel (p, q) inside the clip volume: the ray polynomial r(w) = Σ c_k B_k(w) with
// c_k = Σ_j N_qj T_pjk, and its first root in the clip interval. The shader never sees f:
// everything comes from G through T (column.frag). It runs only where mask.frag's clip mask
// lets it (depth test); shade.frag then shades the pixels with a root.
uniform TEXEL_BUFFER uT;     // from column.frag: texel (j KP + m, p) = T_pj(PACK m ..), packed
uniform float uTolerance;    // root width in w
uniform float uZeroRelative; // |c| below this times max|c| counts as zero
uniform int uMaxSteps;

// (w, its low part in double, ∂g/∂w, ∂g/∂v) at the root; (-1, 0, 0, 0) where the ray has none.
layout(location = 0) out vec4 outRoot;

void main() {
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  outRoot = vec4(-1.0, 0.0, 0.0, 0.0);
  vec2 clip = clipInterval(u, v);
  if (!(clip.x < clip.y)) return;

  int d = degree();
  REAL c[MAX_COEFFS];
  REAL cv[MAX_COEFFS];
  contractBoth(uT, p, q, d + 1, c, cv);
  REAL root = firstRoot(c, d, REAL(clip.x), REAL(clip.y), REAL(uTolerance), REAL(uZeroRelative), uMaxSteps);
  if (root < REAL(0.0)) return;
  float high = float(root);
  // ∂g/∂w and ∂g/∂v for the normal: cv_k = Σ_j N'_qj T_pjk comes with c from the same texels
  // of T, so shade.frag needs only T' (∂g/∂u).
  outRoot = vec4(high, float(root - REAL(high)), float(evaluateBernsteinDerivative(c, d, root)),
                 float(evaluateBernstein(cv, d, root)));
}
