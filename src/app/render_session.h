// One renderer for the life of a command: the GL context and the GPU renderer's programs are
// made once and serve every frame of a turntable or animation.
//
// --renderer auto (the default where GL is built in): the GPU renderer where there is a hardware
// GPU (an EGL device that is not a software rasterizer) or a GL option was given (--gl,
// --precision, --gl-debug); else, on a software rasterizer, whichever app/renderer_choice.h
// estimates faster for the first request's degree and size and the command's frames. The GL
// context is then made only when the GPU renderer is picked.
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
  const std::string& description() const { return m_gpu ? m_gpu->description() : kCpuDescription; }
  // The renderer that drew the last request: "cpu" or "gpu" (surfcast:renderer in the metadata).
  const std::string& used() const { return m_used; }
  // How auto decided ("" unless --renderer auto decided by estimate): surfcast:renderer-choice.
  const std::string& autoChoice() const { return m_autoChoice; }

private:
  inline static const std::string kCpuDescription = "cpu";

  void decide(const RenderRequest& request);

  RendererChoice m_choice;
  bool m_undecided = false; // auto on a software rasterizer: decided by the first request
  std::unique_ptr<GpuSession> m_gpu;
  CpuRenderer m_cpu;
  std::string m_used;
  std::string m_autoChoice;
  bool m_warned = false;
};

} // namespace sc::app
