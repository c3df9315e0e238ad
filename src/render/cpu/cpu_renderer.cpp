#include "render/cpu/cpu_renderer.h"

#include "core/certified_root.h"
#include "core/frustum.h"
#include "core/ray_polynomial.h"
#include "core/timing.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

namespace sc {
namespace {

struct TraceTarget {
  int width = 0;
  int height = 0;
  Image* color = nullptr;
  SurfaceBuffers* surface = nullptr;
};

// Everything a row needs, shared read-only between threads.
struct RayCounts {
  long long hits = 0, steps = 0, rays = 0, repaired = 0, undecided = 0;
};

struct TraceContext {
  const FrustumForm& form;
  const expr::Tape& formula;
  const FrustumMap& map;
  const PixelBasis& columns;
  const PixelBasis& rows;
  const ShadingModel& shading;
  TraceTarget target;
};

struct RowScratch {
  std::vector<double> s, sDerivative;        // S_ik and S'_ik, (d+1)^2
  std::vector<double> bound;                 // max_k Σ_j N_qj |g_ijk|, d+1: the certified bound's rows
  std::vector<DoubleDouble> sExtended;       // S_ik in double-double, filled on the row's first redo
  std::optional<RayPolynomialBuilder> exact; // the rays G cannot certify (created on first use)
  int q = -1;
};

struct PixelHit {
  glm::dvec3 position, gradient, toEye;
  double depth;
};

// Certified root finding on the CPU: double, then double-double for the uncertain rays.
constexpr double kDoubleTolerance = 1e-12;
constexpr double kDoublePositionWidth = 1e-6; // δ in w: 1e-6 of the clip depth range, ~3e-6 R

// S_ik = Σ_j N_qj g_ijk and S'_ik = Σ_j N'_qj g_ijk for row q, and the bound rows.
void contractRow(const TraceContext& ctx, int q, RowScratch& rs) {
  const int n = ctx.form.size();
  const double* g = ctx.form.coefficients().data();
  const double* nq = ctx.rows.row(q);
  const double* dnq = ctx.rows.derivativeRow(q);
  rs.q = q;
  rs.sExtended.clear();
  rs.s.assign(static_cast<std::size_t>(n * n), 0.0);
  rs.sDerivative.assign(static_cast<std::size_t>(n * n), 0.0);
  rs.bound.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<double> absSum(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    std::fill(absSum.begin(), absSum.end(), 0.0);
    for (int j = 0; j < n; ++j) {
      const double* gij = g + (static_cast<std::size_t>(i) * n + j) * n;
      double* s = rs.s.data() + i * n;
      double* ds = rs.sDerivative.data() + i * n;
      for (int k = 0; k < n; ++k) {
        s[k] += nq[j] * gij[k];
        ds[k] += dnq[j] * gij[k];
        absSum[static_cast<std::size_t>(k)] += nq[j] * std::fabs(gij[k]);
      }
    }
    rs.bound[static_cast<std::size_t>(i)] = *std::max_element(absSum.begin(), absSum.end());
  }
}

// S_ik in double-double from G and N in double-double, for the redo of this row's rays.
void contractRowExtended(const TraceContext& ctx, RowScratch& rs) {
  const int n = ctx.form.size(), d = n - 1;
  const std::vector<DoubleDouble>& g = ctx.form.extendedCoefficients();
  std::array<DoubleDouble, kMaxBernsteinDegree + 1> nq{};
  bernsteinBasis<DoubleDouble>(d, DoubleDouble((rs.q + 0.5) / ctx.target.height), nq.data());
  rs.sExtended.assign(static_cast<std::size_t>(n * n), DoubleDouble());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        rs.sExtended[static_cast<std::size_t>(i * n + k)] +=
            nq[static_cast<std::size_t>(j)] * g[(static_cast<std::size_t>(i) * n + j) * n + k];
}

// E_0 = ((2d + 12) u + ρ) Σ_i M_pi max_k Σ_j N_qj |g_ijk|, ρ the CPU stage's error relative to
// the ray's scale (core/certified_root.h, FrustumForm::stageError).
double rayBound(const TraceContext& ctx, const RowScratch& rs, const double* mp, double unit) {
  const int n = ctx.form.size();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += mp[i] * rs.bound[static_cast<std::size_t>(i)];
  return ((2.0 * (n - 1) + 12.0) * unit + ctx.form.stageError()) * sum * (1.0 + 1e-6);
}

// The uncertain ray again: c in double-double from S in double-double and M_p in double-double.
CertifiedRoot redoExtended(const TraceContext& ctx, RowScratch& rs, int p, const Interval& clip, double u) {
  const int n = ctx.form.size(), d = n - 1;
  if (rs.sExtended.empty()) contractRowExtended(ctx, rs);
  std::array<DoubleDouble, kMaxBernsteinDegree + 1> mp{}, c{};
  bernsteinBasis<DoubleDouble>(d, DoubleDouble(u), mp.data());
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      c[static_cast<std::size_t>(k)] +=
          mp[static_cast<std::size_t>(i)] * rs.sExtended[static_cast<std::size_t>(i * n + k)];
  const double bound = rayBound(ctx, rs, ctx.columns.row(p), WorkingPrecision<DoubleDouble>::unit);
  return certifiedFirstRoot(c.data(), d, clip.lo, clip.hi, bound, {kDoubleTolerance, kDoublePositionWidth, 400});
}

// The ray the frustum form could not certify, without it: its polynomial on the clip interval by
// Bernstein arithmetic on the tape (core/ray_polynomial.h, a rigorous bound), and ∇g at the root
// from ∇f at the hit (forward derivatives on the tape), not from G.
CertifiedRoot traceExact(const TraceContext& ctx, RowScratch& rs, double u, double v, const Interval& clip,
                         RayAnswer& answer) {
  if (!rs.exact) rs.exact.emplace(ctx.formula);
  const PointDD a = extendedFrustumPoint(ctx.map, u, v, clip.lo), b = extendedFrustumPoint(ctx.map, u, v, clip.hi);
  const RayPolynomial r = rs.exact->build(a, b);
  CertifiedRoot root;
  root.certainty = Certainty::Uncertain;
  const double length = clip.hi - clip.lo;
  if (r.degree < 0 || !(length > 0.0)) return root;
  root = certifiedFirstRoot(r.c.data(), r.degree, 0.0, 1.0, r.bound,
                            {kDoubleTolerance / length, kDoublePositionWidth / length, 400});
  if (!root.found) return root;
  const DoubleDouble s(root.w);
  const DoubleDouble at[3] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
  DoubleDouble value, grad[3];
  ctx.formula.evaluateWithGradient(at, value, grad);
  root.w = clip.lo + root.w * length;
  const glm::dvec3 gradient(static_cast<double>(grad[0]), static_cast<double>(grad[1]), static_cast<double>(grad[2]));
  const glm::dmat3 jac = ctx.map.jacobian(u, v, root.w); // ∇g = J^T ∇f
  answer.gu = glm::dot(jac[0], gradient);
  answer.gv = glm::dot(jac[1], gradient);
  answer.gw = glm::dot(jac[2], gradient);
  return root;
}

// The first root of ray (p, q) in w and ∇g there (frustum coordinates), certified.
bool traceRay(const TraceContext& ctx, RowScratch& rs, int p, int q, RayAnswer& answer, RayCounts& counts) {
  const int d = ctx.form.degree();
  const int n = d + 1;
  const double u = (p + 0.5) / ctx.target.width;
  const double v = (q + 0.5) / ctx.target.height;
  const Interval clip = ctx.map.clipInterval(u, v);
  answer.found = false;
  answer.certain = true;
  if (clip.empty()) return false;

  // c_k = Σ_i M_pi S_ik: the ray polynomial r(w) = Σ c_k B_k(w).
  std::array<double, kMaxBernsteinDegree + 1> c{};
  const double* mp = ctx.columns.row(p);
  for (int i = 0; i < n; ++i) {
    const double* s = rs.s.data() + i * n;
    for (int k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] += mp[i] * s[k];
  }
  ++counts.rays;
  // The double G is the double-double one rounded (within the unit's budget) when it is kept.
  const double bound = rayBound(ctx, rs, mp, WorkingPrecision<double>::unit);
  CertifiedRoot root =
      certifiedFirstRoot(c.data(), d, clip.lo, clip.hi, bound, {kDoubleTolerance, kDoublePositionWidth, 200});
  counts.steps += root.steps;
  if (!root.certain() && !ctx.form.extendedCoefficients().empty()) {
    ++counts.repaired;
    root = redoExtended(ctx, rs, p, clip, u);
    counts.steps += root.steps;
  }
  if (!root.certain()) {
    CertifiedRoot exact = traceExact(ctx, rs, u, v, clip, answer);
    counts.steps += exact.steps;
    if (exact.certain() || !root.found) {
      answer.certain = exact.certain();
      if (!exact.certain()) ++counts.undecided;
      answer.found = exact.found;
      answer.w = exact.w;
      return exact.found;
    }
  }
  answer.certain = root.certain();
  if (!root.certain()) ++counts.undecided;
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
  answer.found = true;
  answer.w = w;
  answer.gu = evaluateBernstein(cu.data(), d, w);
  answer.gv = evaluateBernstein(cv.data(), d, w);
  answer.gw = evaluateBernsteinDerivative(c.data(), d, w);
  return true;
}

// The first hit of pixel (p, q) and its world gradient, if any.
bool tracePixel(const TraceContext& ctx, RowScratch& rs, int p, int q, PixelHit& hit, RayCounts& counts) {
  RayAnswer a;
  if (!traceRay(ctx, rs, p, q, a, counts)) return false;
  const double u = (p + 0.5) / ctx.target.width;
  const double v = (q + 0.5) / ctx.target.height;
  const double w = a.w;
  // ∇f = J^-T ∇g with J = ∂L/∂(u, v, w).
  const glm::dmat3 jac = ctx.map.jacobian(u, v, w);
  hit.gradient = glm::inverse(glm::transpose(jac)) * glm::dvec3(a.gu, a.gv, a.gw);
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

void traceRow(const TraceContext& ctx, int q, RowScratch& rs, RayCounts& counts) {
  contractRow(ctx, q, rs);
  const CameraFrame frame{ctx.map.right(), ctx.map.up(), ctx.map.forward()};
  const glm::dvec4 bg = ctx.shading.background;
  for (int p = 0; p < ctx.target.width; ++p) {
    PixelHit hit;
    const bool found = tracePixel(ctx, rs, p, q, hit, counts);
    if (ctx.target.color) {
      float* px = ctx.target.color->at(p, q);
      const glm::dvec3 rgb = found ? shadeHit(ctx.shading, frame, hit.gradient, hit.toEye) : glm::dvec3(bg);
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
    for (int q; (q = nextRow.fetch_add(1)) < ctx.target.height;) traceRow(ctx, q, rs, counts);
    const std::lock_guard<std::mutex> lock(mutex);
    total.hits += counts.hits;
    total.steps += counts.steps;
    total.rays += counts.rays;
    total.repaired += counts.repaired;
    total.undecided += counts.undecided;
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  stats.hits += total.hits;
  stats.rootSteps += total.steps;
  stats.rays += total.rays;
  stats.repaired += total.repaired;
  stats.undecided += total.undecided;
  stats.certified = true;
}

} // namespace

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
      for (std::size_t i = starts[r]; i < starts[r + 1]; ++i) traceRay(ctx, rs, rays[i].p, rays[i].q, rays[i], counts);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    stats.rays += counts.rays;
    stats.repaired += counts.repaired;
    stats.undecided += counts.undecided;
    stats.rootSteps += counts.steps;
  };
  std::vector<std::thread> pool;
  const int threads =
      static_cast<int>(std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), starts.size() - 1));
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

const PixelBasis& CpuRenderer::basis(PixelBasis& cache, int count, int degree) {
  if (cache.count != count || cache.degree != degree) cache = makePixelBasis(count, degree);
  return cache;
}

RenderResult CpuRenderer::render(const RenderRequest& req) {
  checkRenderRequest(req);
  RenderResult result;
  const int threads = req.threads > 0 ? req.threads : std::max(1u, std::thread::hardware_concurrency());
  const int s = req.supersampling;
  // G in double-double too: the redo of the rays that double cannot decide.
  const FrustumMap map = runCpuStage(req, m_form, result.stats, true);

  const auto t0 = Clock::now();
  // The color pass at s x s samples per pixel; one sample per pixel for the surface buffers.
  Image big(req.width * s, req.height * s);
  if (req.surfaceBuffers) result.surface.resize(req.width, req.height);
  {
    TraceTarget target{big.width, big.height, &big, s == 1 && req.surfaceBuffers ? &result.surface : nullptr};
    const TraceContext ctx{
        m_form,      *req.formula, map, basis(m_columns, big.width, req.degree), basis(m_rows, big.height, req.degree),
        req.shading, target};
    traceImage(ctx, threads, result.stats);
  }
  if (s > 1 && req.surfaceBuffers) {
    RenderStats ignored;
    TraceTarget target{req.width, req.height, nullptr, &result.surface};
    const TraceContext ctx{
        m_form,      *req.formula, map, basis(m_columns, req.width, req.degree), basis(m_rows, req.height, req.degree),
        req.shading, target};
    traceImage(ctx, threads, ignored);
  }
  result.color = s > 1 ? downsampleBox(big, s) : std::move(big);
  result.stats.raySeconds = secondsSince(t0);
  return result;
}

} // namespace sc
