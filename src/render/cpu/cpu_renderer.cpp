#include "render/cpu/cpu_renderer.h"

#include "core/certified_root.h"
#include "core/frustum.h"
#include "core/ray_polynomial.h"
#include "core/timing.h"
#include "render/cpu/cpu_layers.h"
#include "render/cpu/cpu_trace.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

namespace sc {
namespace {

using namespace cpu;

void traceRow(const TraceContext& ctx, int q, RowScratch& rs, std::vector<RayAnswer>& answers, RayCounts& counts) {
  contractRow(ctx, q, rs);
  answers.resize(static_cast<std::size_t>(ctx.target.width));
  traceRowRays(ctx, rs, q, answers.data(), counts);
  const HitShader shade(ctx.shading, {ctx.map.right(), ctx.map.up(), ctx.map.forward(), ctx.map.eye()});
  const glm::dvec4 bg = ctx.shading.background;
  for (int p = 0; p < ctx.target.width; ++p) {
    const bool found = answers[static_cast<std::size_t>(p)].found;
    PixelHit hit;
    if (found) hit = worldHit(ctx, p, q, answers[static_cast<std::size_t>(p)]);
    if (ctx.target.color) {
      float* px = ctx.target.color->at(p, q);
      const glm::dvec3 rgb = found ? shade(hit.gradient, hit.toEye, hit.position) : glm::dvec3(bg);
      px[0] = static_cast<float>(rgb.r);
      px[1] = static_cast<float>(rgb.g);
      px[2] = static_cast<float>(rgb.b);
      px[3] = found ? 1.0f : static_cast<float>(bg.a);
    }
    if (!found) continue;
    ++counts.hits;
    if (SurfaceBuffers* sb = ctx.target.surface) {
      const std::size_t i = static_cast<std::size_t>(q) * ctx.target.width + p;
      bool back = false;
      const glm::dvec3 nrm = facingNormal(hit.gradient, hit.toEye, back);
      sb->depth[i] = hit.depth;
      for (int a = 0; a < 3; ++a) {
        sb->position[3 * i + a] = hit.position[a];
        sb->normal[3 * i + a] = nrm[a];
      }
    }
  }
}

void traceImage(const TraceContext& ctx, int threads, RenderStats& stats) {
  std::atomic<int> nextRow{0};
  std::mutex mutex;
  RayCounts total;
  const auto worker = [&] {
    RowScratch rs;
    RayCounts counts;
    std::vector<RayAnswer> answers;
    for (int q; (q = nextRow.fetch_add(1)) < ctx.target.height;) traceRow(ctx, q, rs, answers, counts);
    const std::lock_guard<std::mutex> lock(mutex);
    total.add(counts);
  };
  runOnThreads(threads, worker);
  total.addTo(stats);
}

} // namespace

void normalsFromFormula(const expr::Tape& formula, const FrustumMap& map, int width, int height, double within,
                        std::vector<RayAnswer>& rays, RenderStats& stats) {
  stats.formulaNormals += static_cast<long long>(rays.size());
  constexpr std::size_t kChunk = 256; // rays a work item: ~1-2 us each at degree 40
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t from; (from = next.fetch_add(kChunk)) < rays.size();)
      cpu::gradientsFromFormula(formula, map, width, height, within, rays.data() + from,
                                std::min(kChunk, rays.size() - from));
  };
  cpu::runOnThreads(cpu::threadsFor(rays.size() / kChunk + 1), worker);
}

void traceRays(const FrustumForm& form, const expr::Tape& formula, const FrustumMap& map, int width, int height,
               std::vector<RayAnswer>& rays, RenderStats& stats) {
  if (rays.empty()) return;
  const PixelBasis columns = makePixelBasis(width, form.degree()), rows = makePixelBasis(height, form.degree());
  const ShadingModel shading = ShadingModel::standard();
  const TraceContext ctx{form, formula, map, columns, rows, shading, TraceTarget{width, height, nullptr, nullptr}};
  std::sort(rays.begin(), rays.end(),
            [](const RayAnswer& a, const RayAnswer& b) { return a.q != b.q ? a.q < b.q : a.p < b.p; });
  // Work items: runs of rays in one row, shared out over the threads.
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (i == 0 || rays[i].q != rays[i - 1].q) starts.push_back(i);
  starts.push_back(rays.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  const auto worker = [&] {
    RowScratch rs;
    RayCounts counts;
    for (std::size_t r; (r = next.fetch_add(1)) + 1 < starts.size();) {
      contractRow(ctx, rays[starts[r]].q, rs);
      traceRaysOfRow(ctx, rs, rays[starts[r]].q, &rays[starts[r]], starts[r + 1] - starts[r], counts);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    stats.rays += counts.rays;
    stats.repaired += counts.repaired;
    stats.undecided += counts.undecided;
    stats.formulaNormals += counts.normals;
    stats.rootSteps += counts.steps;
  };
  runOnThreads(threadsFor(starts.size() - 1), worker);
}

const PixelBasis& CpuRenderer::basis(PixelBasis& cache, int count, int degree) {
  if (cache.count != count || cache.degree != degree) cache = makePixelBasis(count, degree);
  return cache;
}

namespace {

// The colour pass at s x s samples per pixel (with the surface buffers where s = 1), then the
// surface buffers at one sample per pixel centre where s > 1. trace(target, stats) draws one
// target, with the bases of its size. result holds the CPU stage's statistics.
RenderResult drawTargets(const RenderRequest& req, RenderResult result, int crossings,
                         const std::function<void(const TraceTarget&, RenderStats&)>& trace) {
  const int s = req.supersampling;
  const auto t0 = Clock::now();
  Image big(req.width * s, req.height * s);
  if (req.surfaceBuffers) result.surface.resize(req.width, req.height, crossings);
  trace(TraceTarget{big.width, big.height, &big, s == 1 && req.surfaceBuffers ? &result.surface : nullptr},
        result.stats);
  if (s > 1 && req.surfaceBuffers) {
    RenderStats ignored;
    trace(TraceTarget{req.width, req.height, nullptr, &result.surface}, ignored);
  }
  result.color = s > 1 ? downsampleBox(big, s) : std::move(big);
  result.stats.raySeconds = secondsSince(t0);
  return result;
}

int renderThreads(const RenderRequest& req) {
  return req.threads > 0 ? req.threads : std::max(1u, std::thread::hardware_concurrency());
}

} // namespace

RenderResult CpuRenderer::renderLayers(const RenderRequest& req) {
  RenderResult result;
  const FrustumMap map = runCpuStages(req, m_layerForms, result.stats, true);
  return drawTargets(req, std::move(result), req.rootLayers ? req.layers : 0,
                     [&](const TraceTarget& target, RenderStats& stats) {
                       const cpu::LayerTracer tracer(req, m_layerForms, map, basis(m_columns, target.width, req.degree),
                                                     basis(m_rows, target.height, req.degree), target);
                       cpu::traceLayeredImage(tracer, target, renderThreads(req), stats);
                     });
}

RenderResult CpuRenderer::render(const RenderRequest& req) {
  checkRenderRequest(req);
  if (req.compositing()) return renderLayers(req);
  RenderResult result;
  // G in double-double too: the redo of the rays that double cannot decide.
  const FrustumMap map = runCpuStage(req, m_form, result.stats, true);
  return drawTargets(req, std::move(result), 0, [&](const TraceTarget& target, RenderStats& stats) {
    const TraceContext ctx{m_form,
                           *req.formula,
                           map,
                           basis(m_columns, target.width, req.degree),
                           basis(m_rows, target.height, req.degree),
                           req.shading,
                           target};
    traceImage(ctx, renderThreads(req), stats);
  });
}

} // namespace sc
