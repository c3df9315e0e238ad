// `--renderer auto` (issue "Speed", lever 2): which renderer draws a request faster where the
// only GL is a software rasterizer (Mesa llvmpipe, softpipe). A hardware GPU always gets the
// GPU renderer; this model is only asked where there is none.
//
// On a software rasterizer both renderers run on the same CPU cores, so what decides is the
// work per sample of each at the request's degree, and the GL start-up that only the GPU
// renderer pays: the EGL display, the context, the programs from Mesa's shader cache, and a
// first frame that costs 1.4-2 steady ones (the programs' first use, first-touch of its
// targets). So a one-shot render of a low degree is faster on the CPU, while a turntable's later
// frames cost only the steady frame, where the two are close (docs/benchmarks.md, "Renderer
// choice").
#pragma once

#include <string>

namespace sc::app {

struct RendererEstimate {
  double cpuSeconds = 0.0; // the CPU renderer, all frames
  double gpuSeconds = 0.0; // the GPU renderer on a software rasterizer: start-up and all frames
  bool cpuFaster() const { return cpuSeconds < gpuSeconds; }
};

// The estimate for `frames` frames of `samples` samples (pixels times the anti-aliasing
// samples) each at `degree` (1..40), on a software rasterizer.
RendererEstimate estimateOnSoftwareGl(int degree, double samples, int frames);

// "cpu (auto: software GL only; estimated 0.17 s on the CPU, 0.28 s through GL)": what -v
// prints and the image metadata keeps (surfcast:renderer-choice).
std::string describeAutoChoice(const RendererEstimate& e);

} // namespace sc::app
