#include "app/render_session.h"

#include "app/exit_codes.h"
#include "app/renderer_choice.h"
#include "core/frustum.h"

#include <cstdio>
#include <stdexcept>

namespace sc::app {

RenderSession::RenderSession(const RendererChoice& choice) : m_choice(choice) {
  bool gpu = choice.renderer == "gpu";
  if (choice.renderer == "auto" && gpuBuiltIn()) {
    gpu = choice.glOptionsGiven || hardwareGpuPresent();
    m_undecided = !gpu;
  }
  if (gpu) m_gpu = openGpuSession(choice);
}

void RenderSession::decide(const RenderRequest& req) {
  m_undecided = false;
  const double samples = static_cast<double>(req.width) * req.height * req.supersampling * req.supersampling;
  const RendererEstimate e = estimateOnSoftwareGl(req.degree, samples, m_choice.frames);
  m_autoChoice = describeAutoChoice(e);
  if (!e.cpuFaster()) m_gpu = openGpuSession(m_choice);
}

RenderResult RenderSession::render(const RenderRequest& req) {
  try {
    if (m_undecided) decide(req);
    m_used = "cpu";
    if (!m_gpu) return m_cpu.render(req);
    if (req.degree > m_gpu->maxDegree()) {
      if (!m_warned)
        std::fprintf(stderr, "surfcast: warning: %s renders degrees up to %d only; degree %d uses the CPU renderer\n",
                     m_gpu->description().c_str(), m_gpu->maxDegree(), req.degree);
      m_warned = true;
      return m_cpu.render(req);
    }
    m_used = "gpu";
    return m_gpu->render(req);
  } catch (const CameraError& e) {
    throw UserError{kExitBadInput, std::string("camera: ") + e.what()};
  } catch (const std::invalid_argument& e) {
    throw UserError{kExitBadInput, e.what()};
  }
}

} // namespace sc::app
