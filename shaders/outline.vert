// The root pass's geometry: the clip volume's outline on the image as a triangle fan
// (core/clip_outline.h), or with uOutlineCount 0 one triangle covering the viewport. Pixels
// outside it cannot see the clip volume, and on llvmpipe pixels no primitive covers cost
// nothing, while a shader's branches skip no work (see root.frag).
uniform vec2 uOutline[MAX_OUTLINE]; // normalized device coordinates (MAX_OUTLINE: from the renderer)
uniform int uOutlineCount;

void main() {
  if (uOutlineCount == 0) {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
  } else {
    gl_Position = vec4(uOutline[gl_VertexID], 0.0, 1.0);
  }
}
