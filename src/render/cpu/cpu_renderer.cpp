#include "render/cpu/cpu_renderer.h"

#include "core/frustum.h"
#include "core/root_finder.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

namespace sc {
namespace {

using Clock = std::chrono::steady_clock;

struct TraceTarget {
  int width = 0;
  int height = 0;
  Image* color = nullptr;
  SurfaceBuffers* surface = nullptr;
};

// Everything a row needs, shared read-only between threads.
struct TraceContext {
  const FrustumForm& form;
  const FrustumMap& map;
  const PixelBasis& columns;
  const PixelBasis& rows;
  const ShadingModel& shading;
  TraceTarget target;
};

struct RowScratch {
  std::vector<double> s, sDerivative; // S_ik and S'_ik, (d+1)^2
};

struct PixelHit {
  glm::dvec3 position, gradient, toEye;
  double depth;
};

// S_ik = Σ_j N_qj g_ijk and S'_ik = Σ_j N'_qj g_ijk for row q.
void contractRow(const TraceContext& ctx, int q, RowScratch& rs) {
  const int n = ctx.form.size();
  const double* g = ctx.form.coefficients().data();
  const double* nq = ctx.rows.row(q);
  const double* dnq = ctx.rows.derivativeRow(q);
  rs.s.assign(static_cast<std::size_t>(n * n), 0.0);
  rs.sDerivative.assign(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double* gij = g + (static_cast<std::size_t>(i) * n + j) * n;
      double* s = rs.s.data() + i * n;
      double* ds = rs.sDerivative.data() + i * n;
      for (int k = 0; k < n; ++k) {
        s[k] += nq[j] * gij[k];
        ds[k] += dnq[j] * gij[k];
      }
    }
}

// The first hit of pixel (p, q) and its world gradient, if any.
bool tracePixel(const TraceContext& ctx, const RowScratch& rs, int p, int q, PixelHit& hit, long long& steps) {
  const int d = ctx.form.degree();
  const int n = d + 1;
  const double u = (p + 0.5) / ctx.target.width;
  const double v = (q + 0.5) / ctx.target.height;
  const Interval clip = ctx.map.clipInterval(u, v);
  if (clip.empty()) return false;

  // c_k = Σ_i M_pi S_ik: the ray polynomial r(w) = Σ c_k B_k(w).
  std::array<double, kMaxBernsteinDegree + 1> c{};
  const double* mp = ctx.columns.row(p);
  for (int i = 0; i < n; ++i) {
    const double* s = rs.s.data() + i * n;
    for (int k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] += mp[i] * s[k];
  }
  const RootResult<double> root = firstRoot(c.data(), d, clip.lo, clip.hi);
  steps += root.steps;
  if (!root.found) return false;
  const double w = root.w;

  // ∇g: ∂/∂w from c; ∂/∂u, ∂/∂v from the same contraction with M' and N'.
  std::array<double, kMaxBernsteinDegree + 1> cu{}, cv{};
  const double* dmp = ctx.columns.derivativeRow(p);
  for (int i = 0; i < n; ++i) {
    const double* s = rs.s.data() + i * n;
    const double* ds = rs.sDerivative.data() + i * n;
    for (int k = 0; k < n; ++k) {
      cu[static_cast<std::size_t>(k)] += dmp[i] * s[k];
      cv[static_cast<std::size_t>(k)] += mp[i] * ds[k];
    }
  }
  const double gu = evaluateBernstein(cu.data(), d, w);
  const double gv = evaluateBernstein(cv.data(), d, w);
  const double gw = evaluateBernsteinDerivative(c.data(), d, w);

  // ∇f = J^-T ∇g with J = ∂L/∂(u, v, w).
  const glm::dmat3 jac = ctx.map.jacobian(u, v, w);
  hit.gradient = glm::inverse(glm::transpose(jac)) * glm::dvec3(gu, gv, gw);
  hit.position = ctx.map.worldFromFrustum(u, v, w);
  if (ctx.map.perspective()) {
    hit.depth = glm::length(hit.position - ctx.map.eye());
    hit.toEye = (ctx.map.eye() - hit.position) / hit.depth;
  } else {
    hit.depth = glm::dot(hit.position - ctx.map.eye(), ctx.map.forward());
    hit.toEye = -ctx.map.forward();
  }
  return true;
}

void traceRow(const TraceContext& ctx, int q, RowScratch& rs, long long& hits, long long& steps) {
  contractRow(ctx, q, rs);
  const CameraFrame frame{ctx.map.right(), ctx.map.up(), ctx.map.forward()};
  const glm::dvec4 bg = ctx.shading.background;
  for (int p = 0; p < ctx.target.width; ++p) {
    PixelHit hit;
    const bool found = tracePixel(ctx, rs, p, q, hit, steps);
    if (ctx.target.color) {
      float* px = ctx.target.color->at(p, q);
      const glm::dvec3 rgb = found ? shadeHit(ctx.shading, frame, hit.gradient, hit.toEye) : glm::dvec3(bg);
      px[0] = static_cast<float>(rgb.r);
      px[1] = static_cast<float>(rgb.g);
      px[2] = static_cast<float>(rgb.b);
      px[3] = found ? 1.0f : static_cast<float>(bg.a);
    }
    if (!found) continue;
    ++hits;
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
  std::atomic<long long> hits{0}, steps{0};
  const auto worker = [&] {
    RowScratch rs;
    long long h = 0, s = 0;
    for (int q; (q = nextRow.fetch_add(1)) < ctx.target.height;) traceRow(ctx, q, rs, h, s);
    hits += h;
    steps += s;
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  stats.hits += hits;
  stats.rootSteps += steps;
}

} // namespace

const PixelBasis& CpuRenderer::basis(PixelBasis& cache, int count, int degree) {
  if (cache.count != count || cache.degree != degree) cache = makePixelBasis(count, degree);
  return cache;
}

RenderResult CpuRenderer::render(const RenderRequest& req) {
  checkRenderRequest(req);
  RenderResult result;
  const int threads = req.threads > 0 ? req.threads : std::max(1u, std::thread::hardware_concurrency());
  const int s = req.supersampling;
  const FrustumMap map = runCpuStage(req, m_form, result.stats);

  const auto t0 = Clock::now();
  // The color pass at s x s samples per pixel; one sample per pixel for the surface buffers.
  Image big(req.width * s, req.height * s);
  if (req.surfaceBuffers) result.surface.resize(req.width, req.height);
  {
    TraceTarget target{big.width, big.height, &big, s == 1 && req.surfaceBuffers ? &result.surface : nullptr};
    const TraceContext ctx{m_form, map, basis(m_columns, big.width, req.degree), basis(m_rows, big.height, req.degree),
                           req.shading, target};
    traceImage(ctx, threads, result.stats);
  }
  if (s > 1 && req.surfaceBuffers) {
    RenderStats ignored;
    TraceTarget target{req.width, req.height, nullptr, &result.surface};
    const TraceContext ctx{m_form, map, basis(m_columns, req.width, req.degree), basis(m_rows, req.height, req.degree),
                           req.shading, target};
    traceImage(ctx, threads, ignored);
  }
  result.color = s > 1 ? downsampleBox(big, s) : std::move(big);
  result.stats.raySeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

} // namespace sc
