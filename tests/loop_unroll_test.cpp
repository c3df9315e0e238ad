// The minimal reproducer of why llvmpipe (Mesa 22.3) drew wrong images from degree 33 on, and
// the check of the way around it that shaders/lib/bernstein.glsl takes.
//
// One de Casteljau split of 34 coefficients (degree 33), written as the renderer wrote it: a
// level loop (not unrolled) around inner loops over the coefficients whose bodies are guarded
// by the level (`if (i <= N - level) c[i] = ...`). NIR unrolls a loop of at most 32 iterations;
// from degree 33 the inner loops stay loops, and llvmpipe then computes wrong coefficients. The
// same split with each inner loop written as two loops of at most 32 iterations is right. The
// test asserts the split form on every driver, and prints what the single-loop form gives on
// this one (on Mesa 22.3's llvmpipe: wrong), so a driver update that fixes it shows here.
#include "gl/gl_api.h"
#include "gl/objects.h"
#include "platform/context.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace sc {
namespace {

constexpr int kDegree = 33;
constexpr float kT = 0.37f;

const char* kVertex = R"(#version 330 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
})";

// Pixel x (0..N) writes the split's left and right coefficient x.
const char* kFragment = R"(
uniform float uT;
layout(location = 0) out vec4 outValue;
const int END = N < 32 ? N : 32;

void split(float c[N + 1], float t, out float left[N + 1], out float right[N + 1]) {
  float s = 1.0 - t;
  for (int i = 0; i <= N; ++i) { left[i] = 0.0; right[i] = 0.0; }
  left[N] = c[0];
  for (int level = 1; level <= N; ++level) {
#if TWO_LOOPS
    for (int i = 0; i < END; ++i) if (i <= N - level) c[i] = s * c[i] + t * c[i + 1];
    for (int i = END; i < N; ++i) if (i <= N - level) c[i] = s * c[i] + t * c[i + 1];
    for (int i = 0; i < END; ++i) left[i] = left[i + 1];
    for (int i = END; i < N; ++i) left[i] = left[i + 1];
#else
    for (int i = 0; i < N; ++i) if (i <= N - level) c[i] = s * c[i] + t * c[i + 1];
    for (int i = 0; i < N; ++i) left[i] = left[i + 1];
#endif
    left[N] = c[0];
  }
  right = c;
}

void main() {
  int x = int(gl_FragCoord.x);
  float c[N + 1];
  for (int i = 0; i <= N; ++i) c[i] = cos(1.3 * float(i)); // not foldable: cos at run time
  float left[N + 1], right[N + 1];
  split(c, uT, left, right);
  outValue = vec4(left[x], right[x], 0.0, 1.0);
})";

GLuint compile(GLenum type, const std::string& source) {
  const GLuint shader = gl::gl.CreateShader(type);
  const char* text = source.c_str();
  gl::gl.ShaderSource(shader, 1, &text, nullptr);
  gl::gl.CompileShader(shader);
  GLint ok = 0;
  gl::gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  EXPECT_TRUE(ok) << "shader compile failed";
  return shader;
}

// The shader's left and right coefficients (N + 1 pixels, x = index).
std::vector<float> runSplit(bool twoLoops) {
  const std::string fragment = std::string("#version 330 core\n#define N ") + std::to_string(kDegree) +
                               "\n#define TWO_LOOPS " + (twoLoops ? "1" : "0") + "\n" + kFragment;
  gl::ProgramHandle program = gl::ProgramHandle::create();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertex), fs = compile(GL_FRAGMENT_SHADER, fragment);
  gl::gl.AttachShader(program.id(), vs);
  gl::gl.AttachShader(program.id(), fs);
  gl::gl.LinkProgram(program.id());
  gl::gl.DeleteShader(vs);
  gl::gl.DeleteShader(fs);
  const int width = kDegree + 1;
  gl::Texture target = gl::makeFloatTexture(GL_RGBA32F, width, 1, nullptr);
  gl::Framebuffer fbo = gl::Framebuffer::create();
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
  gl::gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target.id(), 0);
  gl::VertexArray vao = gl::VertexArray::create();
  gl::gl.BindVertexArray(vao.id());
  gl::gl.Viewport(0, 0, width, 1);
  gl::gl.UseProgram(program.id());
  gl::gl.Uniform1f(gl::gl.GetUniformLocation(program.id(), "uT"), kT);
  gl::gl.DrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<float> pixels(static_cast<std::size_t>(width) * 4);
  gl::gl.ReadPixels(0, 0, width, 1, GL_RGBA, GL_FLOAT, pixels.data());
  gl::gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  return pixels;
}

// The largest difference from the split computed on the CPU in double.
double splitError(const std::vector<float>& pixels) {
  std::vector<double> c(kDegree + 1), left(kDegree + 1);
  for (int i = 0; i <= kDegree; ++i) c[static_cast<std::size_t>(i)] = std::cos(1.3f * static_cast<float>(i));
  left[0] = c[0];
  for (int level = 1; level <= kDegree; ++level) {
    for (int i = 0; i <= kDegree - level; ++i)
      c[static_cast<std::size_t>(i)] =
          (1.0 - kT) * c[static_cast<std::size_t>(i)] + kT * c[static_cast<std::size_t>(i + 1)];
    left[static_cast<std::size_t>(level)] = c[0];
  }
  double worst = 0.0;
  for (int i = 0; i <= kDegree; ++i) {
    worst = std::max(worst, std::fabs(pixels[static_cast<std::size_t>(4 * i)] - left[static_cast<std::size_t>(i)]));
    worst = std::max(worst, std::fabs(pixels[static_cast<std::size_t>(4 * i + 1)] - c[static_cast<std::size_t>(i)]));
  }
  return worst;
}

TEST(LoopUnroll, DeCasteljauSplitOfDegree33) {
  std::unique_ptr<platform::GlContext> context;
  ASSERT_NO_THROW(context = platform::createHeadlessContext()) << "no GL context: the GPU tests must run";
  const double twoLoops = splitError(runSplit(true));
  const double oneLoop = splitError(runSplit(false));
  std::printf("%s: degree-33 split, inner loops of 33 iterations: max error %.3g (%s); as two loops: %.3g\n",
              platform::rendererString().c_str(), oneLoop, oneLoop > 1e-4 ? "wrong" : "right", twoLoops);
  // Float rounding of 33 levels of convex combinations of values <= 1: well under 1e-5.
  EXPECT_LT(twoLoops, 1e-5);
}

} // namespace
} // namespace sc
