// Depth-only pass before shade.frag: depth 0 where root.frag found a root, 1 elsewhere;
// shade.frag is drawn at depth 0.5 with GL_GREATER, so it runs only on pixels with a root.
// Why: llvmpipe runs a fragment shader on 8 pixels at once and executes every instruction any
// of them needs, so in one pass a pixel without a root paid for the normal and the shading of
// its neighbours; branches skip nothing. Its early depth test does skip a group of 8 pixels
// that all fail, before the shader runs (measured: Barth's sextic at 512x512 with half the
// image masked, 29 -> 16 ms). A GPU skips such work with the same test.
uniform sampler2D uRoot; // root.frag's output: x >= 0 where the ray has a root

void main() {
  gl_FragDepth = texelFetch(uRoot, ivec2(gl_FragCoord.xy), 0).x >= 0.0 ? 0.0 : 1.0;
}
