// The CPU reference renderer: the frustum-form method of the GPU renderer, in double.
//
// Per frame: G from the formula (core/frustum_form.h). Per row q: S_ik = Σ_j N_qj g_ijk (and
// S'_ik with N'), (d+1)^3 once per row. Per pixel p: c_k = Σ_i M_pi S_ik, (d+1)^2; the first
// root in the clip interval (core/root_finder.h); the exact normal from the Bernstein form;
// two-sided Blinn-Phong (core/shading.h). Rows are shared out over threads.
// It is the fallback renderer and the oracle the GPU renderer is tested against.
#pragma once

#include "core/camera.h"
#include "core/expr/tape.h"
#include "core/frustum_form.h"
#include "core/image.h"
#include "core/shading.h"

namespace sc {

struct RenderRequest {
  const expr::Tape* formula = nullptr;
  int degree = 1;
  Camera camera;
  ClipVolume clip;
  ShadingModel shading = ShadingModel::standard();
  int width = 512;
  int height = 512;
  int supersampling = 1;       // N: N x N samples per pixel, box-filtered
  int threads = 0;             // 0: one per hardware thread
  bool surfaceBuffers = false; // also fill depth/position/normal (one sample at each pixel center)
};

struct RenderStats {
  double sampleSeconds = 0.0;      // F at the nodes
  double coefficientSeconds = 0.0; // G
  double raySeconds = 0.0;         // contraction, root finding and shading for all pixels
  double estimatedRelativeError = 0.0; // of the frustum form (FrustumForm::estimatedRelativeError)
  long long hits = 0;
  long long rootSteps = 0;
};

struct RenderResult {
  Image color;
  SurfaceBuffers surface;
  RenderStats stats;
};

// Largest image side and pixel count accepted (checked before anything is allocated).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 64ll * 1024 * 1024;

class CpuRenderer {
public:
  // Throws CameraError for a degenerate camera, std::invalid_argument for bad sizes.
  RenderResult render(const RenderRequest& request);

private:
  const PixelBasis& basis(PixelBasis& cache, int count, int degree);

  FrustumForm m_form;
  PixelBasis m_columns; // M, M' (cached per width and degree)
  PixelBasis m_rows;    // N, N'
};

} // namespace sc
