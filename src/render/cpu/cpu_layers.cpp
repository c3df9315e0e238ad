// Compositing on the CPU: every crossing of each surface along the ray, in order, blended front
// to back (RenderRequest::surfaces; the GPU twin is shaders/composite.frag).
//
// Per ray, each surface keeps its next crossing, found by the certified trace from where the
// previous one's bracket ended (CertifiedRoot::next: that bracket holds no other root farther
// than the tolerance), so the crossings of all surfaces are merged by w lazily: the nearest is
// shaded and blended, and only its surface searches on. All surfaces share the frustum map, so
// w orders crossings of different surfaces too. Blending, premultiplied, front to back:
//   C += (1 − A) α c,  A += (1 − A) α,
// which is exact order-independent transparency since the crossings come sorted. It stops after
// `layers` crossings, or once A > kOpaqueEnough where no roots AOV is asked for; the background
// is blended last: C + (1 − A) bg. Crossings of two surfaces closer than kCrossingTie in w count
// as one point and go in scene order, so that both renderers blend coincident crossings (a family
// of surfaces through a common curve) alike. One opaque surface: C = c, A = 1, so the colour is
// bit for bit the first-root image's.
#include "render/cpu/cpu_layers.h"

#include "core/scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

namespace sc::cpu {

// The band in w around a touching (or undecided) root within which another root found is that
// root again: the GPU's position width δ (kCrossingTie), far wider than sqrt(2^-106)-sized bands
// of the double-double redo and far below a pixel.
constexpr double kTouchingBand = kCrossingTie;

LayerTracer::LayerTracer(const RenderRequest& req, const std::vector<FrustumForm>& forms, const FrustumMap& map,
                         const PixelBasis& columns, const PixelBasis& rows, TraceTarget target)
    : m_req(req) {
  for (std::size_t s = 0; s < req.surfaces.size(); ++s) {
    ShadingModel shading = req.shading;
    shading.front = req.surfaces[s].front;
    shading.back = req.surfaces[s].back;
    m_shading.push_back(shading);
  }
  for (std::size_t s = 0; s < req.surfaces.size(); ++s) {
    m_contexts.push_back(TraceContext{forms[s], *req.surfaces[s].formula, map, columns, rows, m_shading[s], target});
    m_shaders.emplace_back(m_shading[s], CameraFrame{map.right(), map.up(), map.forward(), map.eye()});
  }
}

// Whether another surface's next crossing lies within kLinePixels pixel footprints of this one
// along the ray (in w: the footprint at the crossing's depth over the ray's length per unit w).
bool LayerTracer::meetsAnother(const SurfaceFront* front, std::size_t count, std::size_t taken, int p, int q,
                               double depth) const {
  const FrustumMap& map = m_contexts[0].map;
  const int height = m_contexts[0].target.height, width = m_contexts[0].target.width;
  const double u = (p + 0.5) / width, v = (q + 0.5) / height;
  const double pixel = 2.0 * map.nearHalfHeight() / height * (map.perspective() ? depth / map.nearDistance() : 1.0);
  const double perW = glm::length(map.worldFromFrustum(u, v, 1.0) - map.worldFromFrustum(u, v, 0.0));
  const double width_w = kLinePixels * pixel / perW;
  for (std::size_t s = 0; s < count; ++s)
    if (s != taken && front[s].live && front[s].answer.w - front[taken].answer.w < width_w) return true;
  return false;
}

void LayerTracer::beginRow(int q, std::vector<RowScratch>& rows) const {
  rows.resize(m_contexts.size());
  for (std::size_t s = 0; s < m_contexts.size(); ++s) contractRow(m_contexts[s], q, rows[s]);
}

LayeredPixel LayerTracer::trace(int p, int q, std::vector<RowScratch>& rows, RayCounts& counts,
                                RayLayer* layers) const {
  const std::size_t count = m_contexts.size();
  std::array<SurfaceFront, kMaxSurfaces> front{};
  for (std::size_t s = 0; s < count; ++s)
    front[s].live = traceRay(m_contexts[s], rows[s], p, q, front[s].answer, counts);
  glm::dvec3 color(0.0);
  double alpha = 0.0;
  LayeredPixel out;
  for (int k = 0; k < m_req.layers; ++k) {
    std::size_t nearest = count;
    for (std::size_t s = 0; s < count; ++s)
      if (front[s].live && (nearest == count || front[s].answer.w < front[nearest].answer.w - kCrossingTie))
        nearest = s;
    if (nearest == count) break;
    const RayAnswer& a = front[nearest].answer;
    const PixelHit hit = worldHit(m_contexts[nearest], p, q, a);
    if (k == 0) out.first = hit;
    if (layers) layers[k] = RayLayer{hit.depth, m_req.surfaces[nearest].index, a.touching};
    ++out.crossings;
    if (a.touching) { // counted once, flagged; not undecided (traceRay counted it so)
      ++counts.touching;
      --counts.undecided;
    }
    if (alpha <= kOpaqueEnough && m_req.intersectionLines &&
        meetsAnother(front.data(), count, nearest, p, q, hit.depth)) {
      alpha += (1.0 - alpha) * kLineInk; // ink (black) in front of the crossing
      ++counts.lines;
    }
    if (alpha <= kOpaqueEnough) {
      const double opacity = m_req.surfaces[nearest].opacity;
      const glm::dvec3 rgb = m_shaders[nearest](hit.gradient, hit.toEye, hit.position);
      color += (1.0 - alpha) * opacity * rgb;
      alpha += (1.0 - alpha) * opacity;
    }
    if (!m_req.rootLayers && alpha > kOpaqueEnough) break;
    // The next crossing of that surface: from the end of this one's bracket, and past w. Around
    // a touching root r stays within its bound on a band of width ~sqrt(bound) (r ≈ a (w − w0)²),
    // wider than the bracket, where a search would find the same root again: it goes on past
    // the band (so past any root it could not decide).
    const bool band = a.touching || !a.certain;
    const double from = std::max({a.next, std::nextafter(a.w, 2.0), band ? a.w + kTouchingBand : 0.0});
    front[nearest].live = traceRay(m_contexts[nearest], rows[nearest], p, q, front[nearest].answer, counts, from);
  }
  const glm::dvec4 bg = m_contexts[0].shading.background;
  out.color = glm::dvec4(color + (1.0 - alpha) * glm::dvec3(bg), alpha + (1.0 - alpha) * bg.a);
  return out;
}

void traceLayeredImage(const LayerTracer& tracer, const TraceTarget& target, int threads, RenderStats& stats) {
  std::atomic<int> nextRow{0};
  std::mutex mutex;
  RayCounts total;
  const int layers = target.surface ? target.surface->layers : 0;
  const auto worker = [&] {
    std::vector<RowScratch> rows;
    std::vector<RayLayer> crossings(static_cast<std::size_t>(kMaxLayers));
    RayCounts counts;
    for (int q; (q = nextRow.fetch_add(1)) < target.height;) {
      tracer.beginRow(q, rows);
      for (int p = 0; p < target.width; ++p) {
        const LayeredPixel px = tracer.trace(p, q, rows, counts, crossings.data());
        const std::size_t i = static_cast<std::size_t>(q) * target.width + p;
        if (target.color) {
          float* c = target.color->at(p, q);
          for (int a = 0; a < 4; ++a) c[a] = static_cast<float>(px.color[a]);
        }
        counts.hits += px.crossings > 0;
        counts.layers += px.crossings;
        SurfaceBuffers* sb = target.surface;
        if (!sb) continue;
        for (int k = 0; k < std::min(px.crossings, layers); ++k) {
          sb->layerDepth[i * layers + k] = crossings[static_cast<std::size_t>(k)].depth;
          sb->layerSurface[i * layers + k] = crossings[static_cast<std::size_t>(k)].surface;
        }
        if (px.crossings == 0) continue;
        bool back = false;
        const glm::dvec3 nrm = facingNormal(px.first.gradient, px.first.toEye, back);
        sb->depth[i] = px.first.depth;
        for (int a = 0; a < 3; ++a) {
          sb->position[3 * i + a] = px.first.position[a];
          sb->normal[3 * i + a] = nrm[a];
        }
      }
    }
    const std::lock_guard<std::mutex> lock(mutex);
    total.add(counts);
  };
  runOnThreads(threads, worker);
  total.addTo(stats);
}

} // namespace sc::cpu
