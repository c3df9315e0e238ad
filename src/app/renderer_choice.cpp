#include "app/renderer_choice.h"

#include <algorithm>
#include <array>
#include <cstdio>

namespace sc::app {
namespace {

// Nanoseconds per sample of each renderer, measured on the CI machine (2 cores, Mesa 22.3.6
// llvmpipe, LLVM 15, 256 bits) on 2026-12-17, after the CPU renderer's SIMD lanes
// (render/cpu/batch_root.h), both renderers within minutes: the compact test formula at 256x256
// (`surfcast bench --stage cpu --degrees D --sizes 256 --repeat 1` and `surfcast bench --frames 3
// --sweep D --gpu-sizes 256`, the steady "wall" of the certified default), degrees 32-40 at 64x64
// (through GL with the CPU's repair of the 7-60% of rays the shaders mark). Degrees 4 and 6
// measured 230 and 228 ns through GL, within the noise: both carry their mean. The CPU figures
// carry kGalleryCpu: on the gallery the CPU renderer's rays cost more, relative to llvmpipe's,
// than on the compact formula (its cpu/gpu frame ratio over the compact formula's at the same
// degree, bench/peers 512 of the same hour: Barth 0.88, Endraß 1.12, Sarti 1.40, Kummer 1.58,
// Chmutov's octic 1.07, Togliatti 1.42; their mean). Both renderers run on the same cores, so
// their ratio carries over to other machines better than either figure.
struct Cost {
  int degree;
  double cpuNs, gpuNs; // cpuNs: the compact formula's, before kGalleryCpu
};
constexpr double kGalleryCpu = 1.24;
constexpr std::array<Cost, 14> kCosts{{{2, 152, 135},
                                       {4, 215, 229},
                                       {6, 233, 229},
                                       {8, 335, 338},
                                       {10, 382, 398},
                                       {12, 424, 488},
                                       {14, 526, 785},
                                       {16, 595, 1284},
                                       {20, 1066, 1664},
                                       {24, 1560, 2490},
                                       {28, 5400, 4162},
                                       {32, 40014, 54101},
                                       {36, 67968, 106250},
                                       {40, 144360, 211254}}};

// The GL start-up on that machine: a 16x16 render through llvmpipe less the same on the CPU
// (EGL display and context, the programs from Mesa's shader cache): 95 ms (5 runs each, 102-148
// against 10-12 ms).
constexpr double kGlStartSeconds = 0.095;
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
