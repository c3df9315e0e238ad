// Certified path, after root.frag: drawn over the whole image at window depth 0.25 with
// GL_EQUAL, no colour writes, inside a GL_ANY_SAMPLES_PASSED query. It passes exactly where
// root.frag marked a ray uncertain (depth 0.25; a constant-depth triangle interpolates its
// depth exactly), so the renderer reads the roots back for the repair only when there are
// any: with most frames certain in double, that saves the 4 MB float readback. On OpenGL ES
// (no sample counts) GpuRenderer::countHalves draws it with colour writes: outMark is 1 where
// the depth test passes.
layout(location = 0) out vec4 outMark;
void main() { outMark = vec4(1.0); }
