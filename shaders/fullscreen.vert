// One triangle that covers the viewport; no vertex buffers (gl_VertexID 0, 1, 2).
// uNdcDepth: its depth in normalized device coordinates; unset (0), window depth 0.5.
uniform float uNdcDepth;

void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0 - 1.0, uNdcDepth, 1.0);
}
