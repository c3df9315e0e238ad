#include "app/render_session.h"

#include "app/exit_codes.h"
#include "core/frustum.h"

#include <cstdio>
#include <stdexcept>

namespace sc::app {

RenderSession::RenderSession(const RendererChoice& choice) {
  if (choice.renderer == "gpu") m_gpu = openGpuSession(choice);
}

RenderResult RenderSession::render(const RenderRequest& req) {
  try {
    if (!m_gpu) return m_cpu.render(req);
    if (req.degree > m_gpu->maxDegree()) {
      if (!m_warned)
        std::fprintf(stderr, "surfcast: warning: %s renders degrees up to %d only; degree %d uses the CPU renderer\n",
                     m_gpu->description().c_str(), m_gpu->maxDegree(), req.degree);
      m_warned = true;
      return m_cpu.render(req);
    }
    return m_gpu->render(req);
  } catch (const CameraError& e) {
    throw UserError{kExitBadInput, std::string("camera: ") + e.what()};
  } catch (const std::invalid_argument& e) {
    throw UserError{kExitBadInput, e.what()};
  }
}

} // namespace sc::app
