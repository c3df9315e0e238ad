// The GPU side of the surfcast command on a headless context (SURFCAST_WITH_GL=ON).
#include "app/gpu_session.h"

#include "app/exit_codes.h"
#include "app/headless_context.h"
#include "platform/context.h"
#include "render/gpu/gpu_renderer.h"

#include <cstdio>
#include <optional>

namespace sc::app {
namespace {

class HeadlessGpuSession : public GpuSession {
public:
  explicit HeadlessGpuSession(const RendererChoice& choice) {
    m_context = openHeadlessContext(choice.gl, choice.glDebug);
    try {
      m_gpu.emplace(parsePrecision(choice.precision));
      m_gpu->setCountHalves(choice.countHalves);
    } catch (const gl::GlError& e) {
      throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
    }
    m_description = "gpu: " + m_context->backend() + ", " + platform::rendererString();
    m_context->release(); // each render takes it, from whichever thread calls
  }

  ~HeadlessGpuSession() override {
    try {
      const platform::CurrentContext current(*m_context); // the renderer frees its GL objects in its own context
      m_gpu.reset();
    } catch (const platform::ContextError&) {
      // Current in another thread: the context's destruction frees its objects with it.
    }
  }

  // Current for the render only, then released: the next render may come from another thread
  // (the Python package), which can take a context only where no thread holds it.
  RenderResult render(const RenderRequest& request) override {
    try {
      const platform::CurrentContext current(*m_context);
      return m_gpu->render(request);
    } catch (const gl::GlError& e) {
      throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
    } catch (const platform::ContextError& e) {
      throw UserError{kExitNoRenderer, e.what()};
    }
  }
  int maxDegree() const override { return m_gpu->maxDegree(); }
  const std::string& description() const override { return m_description; }

private:
  std::unique_ptr<platform::GlContext> m_context; // made before, destroyed after the renderer
  std::optional<GpuRenderer> m_gpu;
  std::string m_description;
};

} // namespace

std::unique_ptr<platform::GlContext> openHeadlessContext(const std::string& gl, bool glDebug) {
  try {
    auto context = platform::createHeadlessContext(platform::backendNamed(gl));
    if (glDebug && !gl::enableDebugOutput())
      std::fprintf(stderr, "surfcast: warning: --gl-debug: this GL context has no KHR_debug\n");
    return context;
  } catch (const platform::ContextError& e) {
    throw UserError{kExitNoRenderer, e.what()};
  }
}

bool gpuBuiltIn() { return true; }

bool hardwareGpuPresent() { return platform::hasHardwareEglDevice(); }

std::string describeRenderer() {
  try {
    const auto context = platform::createHeadlessContext();
    return context->backend() + ", " + platform::rendererString();
  } catch (const platform::ContextError& e) {
    return std::string("none: ") + e.what();
  }
}

std::unique_ptr<GpuSession> openGpuSession(const RendererChoice& choice) {
  return std::make_unique<HeadlessGpuSession>(choice);
}

} // namespace sc::app
