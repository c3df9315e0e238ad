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

// Unit normal facing the viewer; a zero or non-finite gradient (singular point) faces the eye.
vec3 facingNormal(vec3 gradient, vec3 toEye, out bool backSide) {
  float len = length(gradient);
  backSide = false;
  if (!(len > 0.0) || isinf(len) || isnan(len)) return toEye;
  vec3 n = gradient / len;
  backSide = dot(n, toEye) < 0.0;
  return backSide ? -n : n;
}

// With the given materials (composite.frag: each surface its own).
vec3 shadeHitWith(vec3 gradient, vec3 toEye, Material front, Material backMaterial) {
  bool back;
  vec3 n = facingNormal(gradient, toEye, back);
  Material m = back ? backMaterial : front;
  vec3 color = m.ambient * m.color;
  for (int i = 0; i < uLightCount; ++i) {
    vec3 l = uLightDirection[i];
    float diffuse = max(dot(n, l), 0.0);
    if (diffuse <= 0.0) continue;
    vec3 h = normalize(l + toEye);
    float specular = pow(max(dot(n, h), 0.0), m.shininess);
    color += uLightColor[i] * (m.diffuse * diffuse * m.color + m.specular * specular);
  }
  return clamp(color, 0.0, 1.0);
}

vec3 shadeHit(vec3 gradient, vec3 toEye) { return shadeHitWith(gradient, toEye, uFront, uBack); }
