// Depth-only pass that decides where the next, costly pass runs: depth 0 there, 1 elsewhere;
// root.frag and shade.frag are drawn at depth 0.5 with GL_GREATER.
//   MASK_FROM_ROOTS 0: pixels whose ray meets the clip volume (before root.frag);
//   MASK_FROM_ROOTS 1: pixels whose ray has a root (before shade.frag).
// Why: llvmpipe runs a fragment shader on 8 pixels at once and executes every instruction any
// of them needs, so a pixel outside the clip volume paid for the contraction, the normal and
// the shading of its neighbours; branches skip nothing. Its early depth test does skip a group
// of 8 pixels that all fail, before the shader runs (measured: Barth's sextic at 512x512 with
// half the image masked, 29 -> 16 ms). A GPU skips such work with the same test.
#if MASK_FROM_ROOTS
uniform sampler2D uRoot; // root.frag's output: x >= 0 where the ray has a root
#endif

void main() {
#if MASK_FROM_ROOTS
  bool run = texelFetch(uRoot, ivec2(gl_FragCoord.xy), 0).x >= 0.0;
#else
  int p, q;
  float u, v;
  pixelOf(p, q, u, v);
  vec2 clip = clipInterval(u, v);
  bool run = clip.x < clip.y;
#endif
  gl_FragDepth = run ? 0.0 : 1.0;
}
