// The windowed backend (GLFW, run under Xvfb in CI) renders through the same GpuRenderer as the
// headless EGL backend, to the same pixels.
#include "core/expr/polynomial.h"
#include "platform/context.h"
#include "platform/glfw_context.h"
#include "render/gpu/gpu_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace sc {
namespace {

RenderResult renderBarth(const expr::Tape& tape, int degree) {
  RenderRequest req;
  req.formula = &tape;
  req.degree = degree;
  req.clip.radius = 2.188;
  req.camera = defaultCamera(req.clip);
  req.width = req.height = 96;
  GpuRenderer renderer;
  return renderer.render(req);
}

TEST(GlfwWindow, RendersLikeTheHeadlessBackend) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "run under xvfb-run (ctest does)";
  const expr::BoundFormula b =
      expr::compileFormula("4*(phi^2*x^2-y^2)*(phi^2*y^2-z^2)*(phi^2*z^2-x^2)-(1+2*phi)*(x^2+y^2+z^2-1)^2", {});
  const expr::Tape tape(b.folded);
  RenderResult headless;
  {
    const auto egl = platform::createHeadlessContext(platform::Backend::Egl);
    headless = renderBarth(tape, b.degree);
  }
  platform::GlfwWindow window(128, 96, "surfcast test");
  std::printf("window context: %s\n", platform::rendererString().c_str());
  const RenderResult windowed = renderBarth(tape, b.degree);
  ASSERT_EQ(windowed.color.pixels.size(), headless.color.pixels.size());
  float worst = 0;
  int covered = 0;
  for (std::size_t i = 0; i < headless.color.pixels.size(); ++i) {
    worst = std::max(worst, std::fabs(windowed.color.pixels[i] - headless.color.pixels[i]));
    // Pixels off the background (0.13, 0.13, 0.15): the surface covers about a quarter.
    covered += i % 4 == 0 && std::fabs(headless.color.pixels[i + 2] - 0.15f) > 0.05f;
  }
  EXPECT_LE(worst, 1.0f / 255.0f);
  EXPECT_GT(covered, 96 * 96 / 6) << "the surface is drawn";
  window.swapBuffers();
}

TEST(GlfwWindow, NoDisplayIsAClearError) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  try {
    platform::GlfwWindow window(64, 64, "no display");
    FAIL() << "a window opened without a display";
  } catch (const platform::ContextError& e) {
    EXPECT_NE(std::string(e.what()).find("no display"), std::string::npos) << e.what();
  }
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
}

} // namespace
} // namespace sc
