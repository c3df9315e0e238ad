// The CPU renderer's per-ray trace, shared by the first-root image loop (cpu_renderer.cpp) and
// the compositing of all crossings of several surfaces (cpu_layers.cpp). Internal to
// render/cpu.
#pragma once

#include "core/certified_root.h"
#include "core/expr/tape.h"
#include "core/frustum_form.h"
#include "core/image.h"
#include "core/ray_polynomial.h"
#include "core/shading.h"
#include "render/cpu/cpu_renderer.h"

#include <glm/vec3.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace sc::cpu {

struct TraceTarget {
  int width = 0;
  int height = 0;
  Image* color = nullptr;
  SurfaceBuffers* surface = nullptr;
};

// Everything a row needs, shared read-only between threads.
struct RayCounts {
  long long hits = 0, steps = 0, rays = 0, repaired = 0, undecided = 0, touching = 0, layers = 0, lines = 0;
  long long normals = 0; // hits whose normal came from the formula, not G (core/normal_bound.h)
  void add(const RayCounts& o) {
    hits += o.hits;
    steps += o.steps;
    rays += o.rays;
    repaired += o.repaired;
    undecided += o.undecided;
    touching += o.touching;
    layers += o.layers;
    lines += o.lines;
    normals += o.normals;
  }
  void addTo(RenderStats& stats) const {
    stats.hits += hits;
    stats.rootSteps += steps;
    stats.rays += rays;
    stats.repaired += repaired;
    stats.undecided += undecided;
    stats.touching += touching;
    stats.layersFound += layers;
    stats.linePixels += lines;
    stats.formulaNormals += normals;
    stats.certified = true;
  }
};

// Certified root finding on the CPU: double, then double-double for the uncertain rays.
// The tolerance: the bracket width in w at which subdivision and Newton stop, 1e-9 of the depth
// range (~3e-9 R; the certificate is δ below, the agreement tests ask 1e-3 R). Finer, Newton
// takes three times the steps, most of them halvings below the noise of r in double, for the
// same image.
inline constexpr double kDoubleTolerance = 1e-9;
inline constexpr double kDoublePositionWidth = 1e-6; // δ in w: 1e-6 of the clip depth range, ~3e-6 R
// Zoomed in, each is capped to a fraction of a pixel (FrustumMap::pixelCapped says why): the
// tolerance at 1e-6 of one, δ at 1e-3 (about what 1e-6 of the depth range is at the gallery's
// views), so that the default views keep theirs.
inline constexpr double kTolerancePixels = 1e-6, kPositionPixels = 1e-3;
inline double cappedInW(const FrustumMap& map, int height, double inW, double pixels) {
  const double depth = map.farDistance() - map.nearDistance();
  return map.pixelCapped(inW * depth, height, pixels) / depth;
}

struct TraceContext {
  const FrustumForm& form;
  const expr::Tape& formula;
  const FrustumMap& map;
  const PixelBasis& columns;
  const PixelBasis& rows;
  const ShadingModel& shading;
  TraceTarget target;
  double tolerance = cappedInW(map, rows.count, kDoubleTolerance, kTolerancePixels);
  double positionWidth = cappedInW(map, rows.count, kDoublePositionWidth, kPositionPixels);
};

// One row's rays for the lockstep finder (traceRowRays): c in structure-of-arrays form.
struct RowBatch {
  std::vector<double> c, a, b, bound;
  std::vector<Interval> clip;
  std::vector<CertifiedRoot> roots;
};

struct RowScratch {
  std::vector<double> s, sDerivative;        // S_ik and S'_ik, (d+1)^2
  std::vector<double> bound;                 // max_k Σ_j N_qj |g_ijk|, d+1: the certified bound's rows
  std::vector<double> boundDerivative;       // max_k Σ_j |N'_qj| |g_ijk|, d+1: ∂g/∂v's bound
  std::vector<DoubleDouble> sExtended;       // S_ik in double-double, filled on the row's first redo
  std::optional<RayPolynomialBuilder> exact; // the rays G cannot certify (created on first use)
  RowBatch batch;
  int q = -1;
};

struct PixelHit {
  glm::dvec3 position, gradient, toEye;
  double depth;
};


// S_ik = Σ_j N_qj g_ijk and S'_ik = Σ_j N'_qj g_ijk for row q, and the bound rows.
void contractRow(const TraceContext& ctx, int q, RowScratch& rs);

// The first root of ray (p, q) in w at or after `from` and ∇g there (frustum coordinates),
// certified: double, double-double, then the formula's ray polynomial (cpu_renderer.h).
bool traceRay(const TraceContext& ctx, RowScratch& rs, int p, int q, RayAnswer& answer, RayCounts& counts,
              double from = 0.0);

// The same for every ray of row q from w = 0 (contractRow done): answers[p] for p < width, the
// double finder run over SIMD lanes (batch_root.h: the same answers as traceRay's).
void traceRowRays(const TraceContext& ctx, RowScratch& rs, int q, RayAnswer* answers, RayCounts& counts);

// The same for `count` rays of row q, rays[r].p their columns (the GPU's repair; contractRow
// done): each contracted as traceRay does, the finder over SIMD lanes.
void traceRaysOfRow(const TraceContext& ctx, RowScratch& rs, int q, RayAnswer* rays, std::size_t count,
                    RayCounts& counts);

// Runs worker on `threads` threads (this one among them) and waits for all; the workers share
// out their work themselves (an atomic counter of rows).
void runOnThreads(int threads, const std::function<void()>& worker);
// Threads for `work` items: one per hardware thread, no more than there are items, at least one.
int threadsFor(std::size_t work);

// The world hit of a traced ray: position, ∇f, the unit vector to the eye and the depth.
PixelHit worldHit(const TraceContext& ctx, int p, int q, const RayAnswer& answer);

// ∇g = J^T ∇f at each ray's hit L(u, v, w) (w = rays[r].w, pixel (p, q) of a width x height
// image, a root certain within `within` in the world) with ∇f from the formula (forward
// derivatives on the tape, double-double), w first refined by Newton's steps that stay within
// that width: as the CPU takes the normals the frustum form cannot certify, at its own roots.
void gradientsFromFormula(const expr::Tape& formula, const FrustumMap& map, int width, int height, double within,
                          RayAnswer* rays, std::size_t count);

} // namespace sc::cpu
