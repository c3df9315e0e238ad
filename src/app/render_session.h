// One renderer for the life of a command: the GL context and the GPU renderer's programs are
// made once and serve every frame of a turntable or animation.
#pragma once

#include "app/gpu_session.h"
#include "render/cpu/cpu_renderer.h"

#include <memory>
#include <string>

namespace sc::app {

class RenderSession {
public:
  explicit RenderSession(const RendererChoice& choice);
  // Renders; throws UserError with the right exit code for GL, camera and size errors. Degrees
  // above the GPU driver's limit use the CPU renderer, with a one-line warning.
  RenderResult render(const RenderRequest& request);
  // "cpu", or "gpu: EGL surfaceless, llvmpipe ... / 4.5 ..." once a context exists.
  const std::string& description() const { return m_gpu ? m_gpu->description() : m_cpuDescription; }

private:
  std::unique_ptr<GpuSession> m_gpu;
  CpuRenderer m_cpu;
  std::string m_cpuDescription = "cpu";
  bool m_warned = false;
};

} // namespace sc::app
