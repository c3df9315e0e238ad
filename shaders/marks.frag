// Certified path, after root.frag: drawn over the whole image at window depth 0.25 with
// GL_EQUAL, no colour writes, inside a GL_ANY_SAMPLES_PASSED query. It passes exactly where
// root.frag marked a ray uncertain (depth 0.25; a constant-depth triangle interpolates its
// depth exactly), so the renderer reads the roots back for the repair only when there are
// any: with most frames certain in double, that saves the 4 MB float readback.
void main() {}
