// Shader programs on a real driver: every degree bucket compiles (and how long it takes), and
// a broken shader is reported with file:line, the line itself, the GLSL version and defines.
#include "core/expr/polynomial.h"
#include "core/scene.h"
#include "gl/program.h"
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"

#include <gtest/gtest.h>

#include <chrono>

namespace sc {
namespace {

// The root pass's files from the renderer's pass table, with the defines given.
gl::Program buildRootPass(const gl::Defines& defines) {
  const gpu::PassFiles& files = gpu::passFiles(gpu::Pass::Root);
  return gl::Program::build(
      {{GL_VERTEX_SHADER, {files.vertex}},
       {GL_FRAGMENT_SHADER, std::vector<std::string>(files.fragment.begin(), files.fragment.end())}},
      defines);
}

// Every degree 1..40 through the real renderer (program build + a 16x16 frame of a surface of
// that degree), with the time of its first frame, which includes building the program.
TEST(GpuShaders, EveryDegreeBuildsAndRenders) {
  const auto context = platform::createHeadlessContext();
  GpuRenderer renderer;
  int inBlock = 0, inTexture = 0; // how G reached the column pass, over the degrees rendered
  for (int d = 1; d <= 40; ++d) {
    const expr::BoundFormula b = expr::compileFormula(compactTestFormula(d), {});
    ASSERT_EQ(b.degree, d);
    const expr::Tape tape(b.folded);
    RenderRequest req;
    req.formula = &tape;
    req.degree = d;
    req.clip.radius = 1.5;
    req.camera = defaultCamera(req.clip);
    req.width = req.height = 16;
    req.surfaceBuffers = true;
    const auto t0 = std::chrono::steady_clock::now();
    const RenderResult r = renderer.render(req);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool block = renderer.coefficientsInUniformBlock(d);
    (block ? inBlock : inTexture)++;
    std::printf("degree %2d: first frame (program build included) %.3f s, %lld hits, G in a %s\n", d, s, r.stats.hits,
                block ? "uniform block" : "texture");
    EXPECT_GT(r.stats.hits, 20) << "degree " << d;
    EXPECT_EQ(gl::checkError("rendering"), "") << "degree " << d;
  }
  // Both ways of passing G are exercised: a uniform block while it fits (llvmpipe allows
  // 64 KiB: degree 23 and below in float, 19 in double), a texture beyond. Degree 6 (1.5 KiB) fits every GL driver.
  EXPECT_TRUE(renderer.coefficientsInUniformBlock(6));
  EXPECT_GT(inBlock, 10);
  EXPECT_GT(inTexture, 0);
}

TEST(GpuShaders, CompileErrorsNameFileLineAndDefines) {
  const auto context = platform::createHeadlessContext();
  try {
    // The renderer's own defines for degree 4, but for one.
    gpu::ProgramConfig config;
    config.degree = 4;
    config.coefficients = 8;
    config.texelsPerRow = 2;
    gl::Defines defines = gpu::passDefines(config);
    for (auto& [name, value] : defines)
      if (name == "MAX_COEFFS") value = "bogus";
    buildRootPass(defines);
    FAIL() << "a shader with MAX_COEFFS=bogus compiled";
  } catch (const gl::ShaderError& e) {
    const std::string report = e.what();
    EXPECT_NE(report.find("shaders/lib/bernstein.glsl:"), std::string::npos) << report;
    EXPECT_NE(report.find("  > "), std::string::npos) << "offending line shown:\n" << report;
    EXPECT_NE(
        report.find("GLSL 330 core, fragment shader; defines: MAX_DEGREE=4 MAX_COEFFS=bogus KP=2 SURFACE_BUFFERS=0"),
        std::string::npos)
        << report;
  }
}

TEST(GpuShaders, LogParsingHandlesMesaNvidiaAndAngleFormats) {
  const gl::ShaderFile a{"shaders/a.glsl", "line one\nline two\nline three\n"};
  const gl::ShaderFile b{"shaders/b.glsl", "first\nsecond\n"};
  const std::string mesa = gl::describeShaderLog("2:2(5): error: `x' undeclared", {&a, &b}, {{"K", "1"}}, "fragment");
  EXPECT_NE(mesa.find("shaders/b.glsl:2: error: `x' undeclared"), std::string::npos) << mesa;
  EXPECT_NE(mesa.find("  > 2 | second"), std::string::npos) << mesa;
  const std::string nv = gl::describeShaderLog("1(3) : error C1008: undefined variable", {&a, &b}, {}, "fragment");
  EXPECT_NE(nv.find("shaders/a.glsl:3: error C1008: undefined variable"), std::string::npos) << nv;
  EXPECT_NE(nv.find("  > 3 | line three"), std::string::npos) << nv;
  // ANGLE, the browsers' shader compiler (the web page).
  const std::string angle =
      gl::describeShaderLog("ERROR: 2:1: '?:' : ternary operator is not allowed for arrays", {&a, &b}, {}, "fragment");
  EXPECT_NE(angle.find("shaders/b.glsl:1: '?:' : ternary operator is not allowed for arrays"), std::string::npos)
      << angle;
  EXPECT_NE(angle.find("  > 1 | first"), std::string::npos) << angle;
}

// Mesa 22.3 reports some errors found after parsing in source string 0 (the preamble), at the
// right line of an unknown file: the report then names the file whose line names the
// identifier the message quotes (else the first line that names it anywhere).
TEST(GpuShaders, LogInNoFilePointsAtTheLineNamingItsIdentifier) {
  const gl::ShaderFile a{"shaders/a.glsl", "uniform float uScale;\n// kHalf below\n"};
  const gl::ShaderFile b{"shaders/b.glsl", "void f() {}\nconst float kHalf = uScale * 0.5;\nvoid main() {}\n"};
  const std::string message = "error: initializer of const variable `kHalf' must be a constant expression";
  const std::string mesa = gl::describeShaderLog("0:2(19): " + message, {&a, &b}, {}, "fragment");
  EXPECT_NE(mesa.find("shaders/b.glsl:2: " + message + " (the driver named no file: the line that names it)"),
            std::string::npos)
      << mesa;
  EXPECT_NE(mesa.find("  > 2 | const float kHalf = uScale * 0.5;"), std::string::npos) << mesa;
  const std::string noLine = gl::describeShaderLog("0:0(0): " + message, {&b, &a}, {}, "fragment");
  EXPECT_NE(noLine.find("shaders/b.glsl:2: " + message), std::string::npos) << noLine;
  const std::string unnamed = gl::describeShaderLog("0:0(0): error: too many uniforms", {&a, &b}, {}, "fragment");
  EXPECT_NE(unnamed.find("(fragment shader preamble: #version and the defines below) error: too many uniforms"),
            std::string::npos)
      << unnamed;
}

} // namespace
} // namespace sc

namespace sc {
namespace {

// --gl-debug: with KHR_debug on, a GL error is reported on stderr inside the call that made it.
TEST(GpuShaders, GlDebugOutputReportsErrorsAsTheyHappen) {
  const auto context = platform::createHeadlessContext();
  ASSERT_TRUE(gl::enableDebugOutput()) << "llvmpipe has KHR_debug";
  testing::internal::CaptureStderr();
  gl::gl.BindTexture(GL_TEXTURE_2D, 987654); // never generated: GL_INVALID_OPERATION in a core context
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("surfcast: GL debug (high, error"), std::string::npos) << log;
  EXPECT_NE(gl::checkError("binding a name never generated"), "");
}

} // namespace
} // namespace sc
