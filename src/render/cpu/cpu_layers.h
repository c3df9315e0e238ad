// Compositing on the CPU (cpu_layers.cpp): all crossings of several surfaces per ray, merged
// by depth, shaded each with its own surface's material, blended front to back. Used by
// CpuRenderer for RenderRequest::surfaces, and by the GPU renderer for the pixels its
// composite pass could not certify. Internal to render/.
#pragma once

#include "render/cpu/cpu_trace.h"
#include "render/render_types.h"

#include <glm/vec4.hpp>

#include <vector>

namespace sc::cpu {

// One crossing: its distance along the ray (as SurfaceBuffers::depth), its surface's index in
// scene order, and whether it was flagged as touching (even multiplicity).
struct RayLayer {
  double depth = 0.0;
  int surface = 0;
  bool touching = false;
};

struct LayeredPixel {
  glm::dvec4 color{0.0}; // composited over the background, straight RGBA
  int crossings = 0;     // found (at most the request's layers)
  PixelHit first{};      // the nearest crossing, where crossings > 0
};

struct SurfaceFront { // a surface's next crossing on the ray being traced
  RayAnswer answer;
  bool live = false;
};

class LayerTracer {
public:
  // forms[s]: G of req.surfaces[s] at req.degree, in double-double too (FrustumForm::compute
  // with extended). All references must outlive the tracer.
  LayerTracer(const RenderRequest& req, const std::vector<FrustumForm>& forms, const FrustumMap& map,
              const PixelBasis& columns, const PixelBasis& rows, TraceTarget target);
  LayerTracer(const LayerTracer&) = delete; // m_contexts and m_shaders refer to m_shading
  LayerTracer& operator=(const LayerTracer&) = delete;
  // Once per row q before trace() on it; rows: one scratch per surface, per thread.
  void beginRow(int q, std::vector<RowScratch>& rows) const;
  // Pixel (p, q); layers (room for the request's layers, or null): its crossings in order.
  LayeredPixel trace(int p, int q, std::vector<RowScratch>& rows, RayCounts& counts, RayLayer* layers) const;

private:
  bool meetsAnother(const SurfaceFront* front, std::size_t count, std::size_t taken, int p, int q, double depth) const;

  const RenderRequest& m_req;
  std::vector<ShadingModel> m_shading; // the request's, with each surface's materials
  std::vector<TraceContext> m_contexts;
  std::vector<HitShader> m_shaders; // m_shading's, for the view (lights' directions once)
};

// Every pixel of target (colour, surface buffers and crossings where given), rows shared out
// over threads; counts into stats.
void traceLayeredImage(const LayerTracer& tracer, const TraceTarget& target, int threads, RenderStats& stats);

} // namespace sc::cpu
