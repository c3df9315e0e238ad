// Shader programs on a real driver: every degree bucket compiles (and how long it takes), and
// a broken shader is reported with file:line, the line itself, the GLSL version and defines.
#include "gl/program.h"
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"

#include <gtest/gtest.h>

#include <chrono>

namespace sc {
namespace {

gl::Program buildSurface(const gl::Defines& defines) {
  return gl::Program::build({{GL_VERTEX_SHADER, {"fullscreen.vert"}},
                             {GL_FRAGMENT_SHADER,
                              {"lib/bernstein.glsl", "lib/root_finder.glsl", "lib/frustum.glsl", "lib/shading.glsl", "surface.frag"}}},
                            defines);
}

TEST(GpuShaders, EveryDegreeBucketCompilesQuickly) {
  const auto context = platform::createHeadlessContext();
  for (int bucket : {4, 8, 12, 16, 24, 32, 40}) {
    const auto t0 = std::chrono::steady_clock::now();
    const gl::Program p = buildSurface({{"MAX_DEGREE", std::to_string(bucket)}, {"MAX_COEFFS", std::to_string(bucket + 1)}});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("MAX_DEGREE %2d: surface program built in %.3f s\n", bucket, s);
    EXPECT_TRUE(static_cast<bool>(p));
    EXPECT_EQ(GpuRenderer::degreeBucket(bucket), bucket);
  }
  EXPECT_EQ(gl::checkError("building programs"), "");
}

TEST(GpuShaders, CompileErrorsNameFileLineAndDefines) {
  const auto context = platform::createHeadlessContext();
  try {
    buildSurface({{"MAX_DEGREE", "4"}, {"MAX_COEFFS", "bogus"}});
    FAIL() << "a shader with MAX_COEFFS=bogus compiled";
  } catch (const gl::ShaderError& e) {
    const std::string report = e.what();
    EXPECT_NE(report.find("shaders/lib/bernstein.glsl:"), std::string::npos) << report;
    EXPECT_NE(report.find("  > "), std::string::npos) << "offending line shown:\n" << report;
    EXPECT_NE(report.find("GLSL 330 core, fragment shader; defines: MAX_DEGREE=4 MAX_COEFFS=bogus"), std::string::npos)
        << report;
  }
}

TEST(GpuShaders, LogParsingHandlesMesaAndNvidiaFormats) {
  const gl::ShaderFile a{"shaders/a.glsl", "line one\nline two\nline three\n"};
  const gl::ShaderFile b{"shaders/b.glsl", "first\nsecond\n"};
  const std::string mesa = gl::describeShaderLog("2:2(5): error: `x' undeclared", {&a, &b}, {{"K", "1"}}, "fragment");
  EXPECT_NE(mesa.find("shaders/b.glsl:2: error: `x' undeclared"), std::string::npos) << mesa;
  EXPECT_NE(mesa.find("  > 2 | second"), std::string::npos) << mesa;
  const std::string nv = gl::describeShaderLog("1(3) : error C1008: undefined variable", {&a, &b}, {}, "fragment");
  EXPECT_NE(nv.find("shaders/a.glsl:3: error C1008: undefined variable"), std::string::npos) << nv;
  EXPECT_NE(nv.find("  > 3 | line three"), std::string::npos) << nv;
}

} // namespace
} // namespace sc
