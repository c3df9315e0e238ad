#include "app/renderer_choice.h"

#include <algorithm>
#include <array>
#include <cstdio>

namespace sc::app {
namespace {

// Nanoseconds per sample of each renderer on the reference machine, the compact test formula
// (docs/benchmarks.md, "Behind the code": the commands that give them). The CPU figures carry
// kGalleryCpu: on the gallery the CPU renderer's rays cost less, relative to llvmpipe's, than
// on the compact formula (the mean of that ratio over six gallery surfaces). Both renderers run
// on the same cores, so their ratio carries over to other machines better than either figure.
struct Cost {
  int degree;
  double cpuNs, gpuNs; // cpuNs: the compact formula's, before kGalleryCpu
};
constexpr double kGalleryCpu = 0.79;
constexpr std::array<Cost, 14> kCosts{{{2, 78, 63},
                                       {4, 99, 90},
                                       {6, 107, 104},
                                       {8, 159, 131},
                                       {10, 159, 159},
                                       {12, 214, 204},
                                       {14, 235, 377},
                                       {16, 249, 385},
                                       {20, 412, 630},
                                       {24, 575, 891},
                                       {28, 2426, 2058},
                                       {32, 9637, 2963},
                                       {36, 15948, 3804},
                                       {40, 20940, 5035}}};

// The GL start-up on that machine: a 16x16 render through llvmpipe less the same on the CPU
// (EGL display and context, the programs from Mesa's shader cache).
constexpr double kGlStartSeconds = 0.078;
// The GPU renderer's first frame costs more than a steady one (first-touch of its targets):
// half a frame more, so that the choice leans to the GPU where the two are close.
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
  e.cpuSeconds = 1e-9 * c.cpuNs * kGalleryCpu * samples * frames;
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
