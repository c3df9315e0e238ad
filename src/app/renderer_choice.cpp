#include "app/renderer_choice.h"

#include <algorithm>
#include <array>
#include <cstdio>

namespace sc::app {
namespace {

// Nanoseconds per sample of each renderer, measured on the CI machine (2 cores, Mesa 22.3.6
// llvmpipe, LLVM 15, 256 bits): the compact test formula at 256x256 (`surfcast bench --stage
// cpu --degrees D --sizes 256 --repeat 1` and `surfcast bench --sweep D --gpu-sizes 256`, the
// steady "wall" of the certified default), degrees 36 and 40 on the CPU at 64x64; degrees 8
// and 12 are Endraß's octic and Sarti's dodecic at 512x512, whose rays cost the CPU more than
// the compact formula's (1.9x and 2.2x llvmpipe's, against 1.6x), and the CPU figures above 12
// carry Sarti's factor over the compact formula at 12 (kGalleryCpu). Both renderers run on the
// same cores, so their ratio carries over to other machines better than either figure.
struct Cost {
  int degree;
  double cpuNs, gpuNs;
};
constexpr double kGalleryCpu = 1900.0 / 1300.0; // Sarti's CPU cost over the compact formula's at 12
constexpr std::array<Cost, 14> kCosts{{{2, 340, 221},
                                       {4, 504, 325},
                                       {6, 662, 385},
                                       {8, 905, 470},
                                       {10, 1180, 630},
                                       {12, 1900, 860},
                                       {14, 1730 * kGalleryCpu, 1256},
                                       {16, 1933 * kGalleryCpu, 1454},
                                       {20, 3380 * kGalleryCpu, 2450},
                                       {24, 4690 * kGalleryCpu, 3580},
                                       {28, 17150 * kGalleryCpu, 5940},
                                       {32, 60500 * kGalleryCpu, 25000},
                                       {36, 278000 * kGalleryCpu, 108000},
                                       {40, 543000 * kGalleryCpu, 270000}}};

// The GL start-up on that machine: a 16x16 render through llvmpipe less the same on the CPU
// (EGL display and context, the programs from Mesa's shader cache): 114 ms.
constexpr double kGlStartSeconds = 0.114;
// The GPU renderer's first frame costs more than a steady one (first-touch of its targets;
// measured at 512x512: Barth 2.0x, Endraß 2.0x, Sarti 1.4x): half a frame more, so that the
// choice leans to the GPU where the two are close.
constexpr double kFirstFrameExtra = 0.5;

Cost costAt(int degree) {
  const int d = std::clamp(degree, 2, 40);
  for (std::size_t i = 1; i < kCosts.size(); ++i) {
    if (kCosts[i].degree < d) continue;
    const Cost& a = kCosts[i - 1];
    const Cost& b = kCosts[i];
    const double s = static_cast<double>(d - a.degree) / (b.degree - a.degree); // linear between rows
    return {d, a.cpuNs + s * (b.cpuNs - a.cpuNs), a.gpuNs + s * (b.gpuNs - a.gpuNs)};
  }
  return kCosts.back();
}

} // namespace

RendererEstimate estimateOnSoftwareGl(int degree, double samples, int frames) {
  const Cost c = costAt(degree);
  RendererEstimate e;
  e.cpuSeconds = 1e-9 * c.cpuNs * samples * frames;
  e.gpuSeconds = kGlStartSeconds + 1e-9 * c.gpuNs * samples * (frames + kFirstFrameExtra);
  return e;
}

std::string describeAutoChoice(const RendererEstimate& e) {
  char text[160];
  std::snprintf(text, sizeof text, "%s (auto: software GL only; estimated %.2f s on the CPU, %.2f s through GL)",
                e.cpuFaster() ? "cpu" : "gpu", e.cpuSeconds, e.gpuSeconds);
  return text;
}

} // namespace sc::app
