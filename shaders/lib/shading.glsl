// Two-sided Blinn-Phong, GPU twin of src/core/shading.h: the side ∇f points to is the front.
// MAX_LIGHTS: from the renderer (kMaxLights, core/shading.h).

struct Material {
  vec3 color;
  float ambient;
  float diffuse;
  float specular;
  float shininess;
};

uniform Material uFront;
uniform Material uBack;
uniform int uLightCount;
uniform vec3 uLightDirection[MAX_LIGHTS]; // world space, unit, toward the light
uniform vec3 uLightColor[MAX_LIGHTS];
uniform vec4 uLightPoint[MAX_LIGHTS];     // w = 1: a point light at xyz (world), else directional
uniform vec4 uHighlightPoint;             // w = 1: highlights seen from xyz (world), not along the ray
uniform vec2 uDepthCue;                   // near, far distance along the view axis; far <= near: off

// Unit normal facing the viewer; a zero or non-finite gradient (singular point) faces the eye.
vec3 facingNormal(vec3 gradient, vec3 toEye, out bool backSide) {
  float len = length(gradient);
  backSide = false;
  if (!(len > 0.0) || isinf(len) || isnan(len)) return toEye;
  vec3 n = gradient / len;
  backSide = dot(n, toEye) < 0.0;
  return backSide ? -n : n;
}

// With the given materials (composite.frag: each surface its own). position: the hit (world);
// axial: its distance from the eye along the view axis (for the depth cue).
vec3 shadeHitWith(vec3 gradient, vec3 toEye, vec3 position, float axial, Material front, Material backMaterial) {
  bool back;
  vec3 n = facingNormal(gradient, toEye, back);
  Material m = front; // no ?: on structures in WebGL
  if (back) m = backMaterial;
  vec3 viewer = uHighlightPoint.w > 0.5 ? normalize(uHighlightPoint.xyz - position) : toEye;
  vec3 color = m.ambient * m.color;
  for (int i = 0; i < uLightCount; ++i) {
    vec3 l = uLightPoint[i].w > 0.5 ? normalize(uLightPoint[i].xyz - position) : uLightDirection[i];
    float diffuse = max(dot(n, l), 0.0);
    if (diffuse <= 0.0) continue;
    vec3 h = normalize(l + viewer);
    float specular = pow(max(dot(n, h), 0.0), m.shininess);
    color += uLightColor[i] * (m.diffuse * diffuse * m.color + m.specular * specular);
  }
  color = clamp(color, 0.0, 1.0);
  if (uDepthCue.y > uDepthCue.x) color *= clamp((uDepthCue.y - axial) / (uDepthCue.y - uDepthCue.x), 0.0, 1.0);
  return color;
}

vec3 shadeHit(vec3 gradient, vec3 toEye, vec3 position, float axial) {
  return shadeHitWith(gradient, toEye, position, axial, uFront, uBack);
}
