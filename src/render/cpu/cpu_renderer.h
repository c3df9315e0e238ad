// The CPU reference renderer: the frustum-form method of the GPU renderer, in double.
//
// Per frame: G from the formula (core/frustum_form.h). Per row q: S_ik = Σ_j N_qj g_ijk (and
// S'_ik with N'), (d+1)^3 once per row. Per pixel p: c_k = Σ_i M_pi S_ik, (d+1)^2; the first
// root in the clip interval, certified (core/certified_root.h, run over a row's rays in the
// lanes of SIMD vectors: batch_root.h, the same answers bit for bit): in double, redone in
// double-double, and, where G itself cannot decide (its measured error, FrustumForm::stageError),
// from the ray's polynomial computed from the formula without G (core/ray_polynomial.h); the
// exact normal from the Bernstein form (or ∇f there); two-sided Blinn-Phong (core/shading.h).
// Rows are shared out over threads.
// It is the fallback renderer and the oracle the GPU renderer is tested against.
#pragma once

#include "core/frustum_form.h"
#include "render/render_types.h"

#include <vector>

namespace sc {

// One ray of a width x height image and its certified first root (w, ∇g in frustum
// coordinates), from traceRays.
struct RayAnswer {
  int p = 0, q = 0; // pixel column, and row counted from the top
  bool found = false;
  bool certain = true;
  double w = -1.0, gu = 0.0, gv = 0.0, gw = 0.0;
  double next = -1.0;    // where the search for the next root may start (CertifiedRoot::next)
  bool touching = false; // CertifiedRoot::touching
};

// The CPU renderer's certified trace (double, redone in double-double where double cannot
// decide, and from the formula's ray polynomial where G cannot) of the listed rays only: the GPU
// renderer's repair of the rays its float pass marked. form must hold G in double-double
// (FrustumForm::compute with extended) computed from formula. Counts into stats.
void traceRays(const FrustumForm& form, const expr::Tape& formula, const FrustumMap& map, int width, int height,
               std::vector<RayAnswer>& rays, RenderStats& stats);

// The normals of certain roots that the GPU's certified float could not certify (root.frag's
// normal mark): ∇g at each ray's w from the formula, as the CPU's own are taken where G cannot
// certify them (cpu::gradientsFromFormula; `within`: the width in the world the roots are certain
// to), on the CPU's threads. Counts stats.formulaNormals.
void normalsFromFormula(const expr::Tape& formula, const FrustumMap& map, int width, int height, double within,
                        std::vector<RayAnswer>& rays, RenderStats& stats);

class CpuRenderer {
public:
  // Throws CameraError for a degenerate camera, std::invalid_argument for bad sizes.
  RenderResult render(const RenderRequest& request);

private:
  const PixelBasis& basis(PixelBasis& cache, int count, int degree);
  RenderResult renderLayers(const RenderRequest& request); // RenderRequest::surfaces (cpu_layers.h)

  FrustumForm m_form;
  std::vector<FrustumForm> m_layerForms; // compositing: one G per surface
  PixelBasis m_columns;                  // M, M' (cached per width and degree)
  PixelBasis m_rows;                     // N, N'
};

} // namespace sc
