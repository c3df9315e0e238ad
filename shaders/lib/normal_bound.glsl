// Whether the normal at a certain root is certain too (core/normal_bound.h, its CPU twins
// normalCertainWithoutU and normalCertain; root.frag in certified double, and in a deep band's
// window in certified float): the frustum form's ∇g carries errors
// of the size of g over the whole frustum, while ∇f vanishes at a singular point; zoomed in,
// its normals turned by up to 90° with every root certain. root.frag has ∂g/∂v and ∂g/∂w but not ∂g/∂u (shade.frag's, from T'),
// so the lower bound on |∇f| is the computed gradient's part across a_u (J^-T's first column),
// which ∂g/∂u cannot change; E = Σ_i |a_i| e_i bounds the error J^-T δg. Certain where
// E ≤ sin(kCertainNormalAngle) (L − E) (CERTAIN_NORMAL_SINE, from core/normal_bound.h); E is
// widened by 1e-3 for float's own rounding of J^-T and the sums.

bool normalCertainWithoutU(mat3 jacobian, float gv, float gw, vec3 error) {
  mat3 a = inverse(transpose(jacobian));
  vec3 part = gv * a[1] + gw * a[2];
  vec3 across = normalize(a[0]);
  float lower = length(part - dot(part, across) * across);
  float e = (length(a[0]) * error.x + length(a[1]) * error.y + length(a[2]) * error.z) * 1.001;
  return !isinf(e) && !isnan(e) && !isnan(lower) && e <= float(CERTAIN_NORMAL_SINE) * (lower - e);
}

// With ∂g/∂u known too (a deep band's T'): the lower bound on |∇f| is |J^-T g| - E.
bool normalCertain(mat3 jacobian, vec3 g, vec3 error) {
  mat3 a = inverse(transpose(jacobian));
  float lower = length(a * g);
  float e = (length(a[0]) * error.x + length(a[1]) * error.y + length(a[2]) * error.z) * 1.001;
  return !isinf(e) && !isnan(e) && !isnan(lower) && e <= float(CERTAIN_NORMAL_SINE) * (lower - e);
}
