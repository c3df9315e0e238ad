// The frustum map L (GPU twin of src/core/frustum.h):
//   Pn(u,v) = E + n F + (2u-1) wn R + (1-2v) hn U,  Pf likewise with f, wf, hf,
//   L(u,v,w) = (1-w) Pn + w Pf;  v grows downward (image rows from the top).
uniform vec3 uEye;
uniform vec3 uRight;
uniform vec3 uUp;
uniform vec3 uForward;
uniform vec2 uNearFar;       // n, f
uniform vec2 uNearHalf;      // wn, hn
uniform vec2 uFarHalf;       // wf, hf
uniform int uPerspective;    // 1 perspective, 0 orthographic
uniform int uClipShape;      // 0 sphere, 1 box, 2 none
uniform vec3 uClipCenter;
uniform float uClipRadius;
uniform vec3 uClipHalfExtent;
uniform ivec2 uImageSize;    // W, H in samples

// This fragment's pixel: column p, row q from the top, and its center (u, v) in [0,1]^2.
void pixelOf(out int p, out int q, out float u, out float v) {
  p = int(gl_FragCoord.x);
  q = uImageSize.y - 1 - int(gl_FragCoord.y);
  u = (float(p) + 0.5) / float(uImageSize.x);
  v = (float(q) + 0.5) / float(uImageSize.y);
}

vec3 nearPoint(float u, float v) {
  return uEye + uNearFar.x * uForward + (2.0 * u - 1.0) * uNearHalf.x * uRight + (1.0 - 2.0 * v) * uNearHalf.y * uUp;
}

vec3 farPoint(float u, float v) {
  return uEye + uNearFar.y * uForward + (2.0 * u - 1.0) * uFarHalf.x * uRight + (1.0 - 2.0 * v) * uFarHalf.y * uUp;
}

vec3 worldFromFrustum(float u, float v, float w) { return mix(nearPoint(u, v), farPoint(u, v), w); }

// Columns ∂L/∂u, ∂L/∂v, ∂L/∂w.
mat3 frustumJacobian(float u, float v, float w) {
  vec2 halfSize = mix(uNearHalf, uFarHalf, w);
  return mat3(2.0 * halfSize.x * uRight, -2.0 * halfSize.y * uUp, farPoint(u, v) - nearPoint(u, v));
}

// The w-interval of the ray inside the clip volume; empty when x > y.
vec2 clipInterval(float u, float v) {
  if (uClipShape == 2) return vec2(0.0, 1.0);
  vec3 p = nearPoint(u, v);
  vec3 d = farPoint(u, v) - p;
  vec2 r;
  if (uClipShape == 0) {
    vec3 pc = p - uClipCenter;
    float a = dot(d, d), b = 2.0 * dot(d, pc), c = dot(pc, pc) - uClipRadius * uClipRadius;
    float disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return vec2(1.0, 0.0);
    float q = -0.5 * (b + (b >= 0.0 ? sqrt(disc) : -sqrt(disc)));
    float r0 = q / a, r1 = q != 0.0 ? c / q : r0;
    r = vec2(min(r0, r1), max(r0, r1));
  } else {
    vec3 inv = 1.0 / d;
    vec3 t0 = (uClipCenter - uClipHalfExtent - p) * inv;
    vec3 t1 = (uClipCenter + uClipHalfExtent - p) * inv;
    vec3 tmin = min(t0, t1), tmax = max(t0, t1);
    r = vec2(max(max(tmin.x, tmin.y), tmin.z), min(min(tmax.x, tmax.y), tmax.z));
  }
  return vec2(max(r.x, 0.0), min(r.y, 1.0));
}

#if CERTIFIED
// The certified passes take every pixel's clip interval from the CPU in double, rounded to
// float (texel q W + p of uClip; core/column_bands.h's computeClipIntervals): float's own
// quadratic errs by 1e-6 and more, and a certain answer on the wrong interval is wrong.
uniform FLOAT_BUFFER uClip;
vec2 pixelClipInterval(int p, int q, float u, float v) { return FETCH(uClip, q * uImageSize.x + p).xy; }
#else
vec2 pixelClipInterval(int p, int q, float u, float v) { return clipInterval(u, v); }
#endif
