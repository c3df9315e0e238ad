#include "app/render_session.h"

#include "app/exit_codes.h"
#include "core/frustum.h"

#include <cstdio>

namespace sc::app {

RenderSession::RenderSession(const RendererChoice& choice) {
  if (choice.renderer != "gpu") return;
  const platform::Backend backend = choice.gl == "egl"      ? platform::Backend::Egl
                                    : choice.gl == "osmesa" ? platform::Backend::OsMesa
                                                            : platform::Backend::Auto;
  try {
    m_context = platform::createHeadlessContext(backend);
    m_gpu.emplace(parsePrecision(choice.precision));
  } catch (const platform::ContextError& e) {
    throw UserError{kExitNoRenderer, e.what()};
  } catch (const gl::GlError& e) {
    throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
  }
  m_description = "gpu: " + m_context->backend() + ", " + platform::rendererString();
}

RenderResult RenderSession::render(const RenderRequest& req) {
  try {
    if (!m_gpu) return m_cpu.render(req);
    if (req.degree > m_gpu->maxDegree()) {
      if (!m_warned)
        std::fprintf(stderr, "surfcast: warning: %s renders degrees up to %d only; degree %d uses the CPU renderer\n",
                     platform::rendererString().c_str(), m_gpu->maxDegree(), req.degree);
      m_warned = true;
      return m_cpu.render(req);
    }
    return m_gpu->render(req);
  } catch (const gl::GlError& e) {
    throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
  } catch (const CameraError& e) {
    throw UserError{kExitBadInput, std::string("camera: ") + e.what()};
  } catch (const std::invalid_argument& e) {
    throw UserError{kExitBadInput, e.what()};
  }
}

} // namespace sc::app
