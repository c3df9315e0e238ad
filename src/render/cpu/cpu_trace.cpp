#include "render/cpu/cpu_trace.h"

#include "core/certified_root.h"
#include "core/column_bands.h"
#include "core/frustum.h"
#include "core/normal_bound.h"
#include "render/cpu/batch_root.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

namespace sc::cpu {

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
  rs.boundDerivative.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<double> absSum(static_cast<std::size_t>(n)), absDerivative(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    std::fill(absSum.begin(), absSum.end(), 0.0);
    std::fill(absDerivative.begin(), absDerivative.end(), 0.0);
    for (int j = 0; j < n; ++j) {
      const double* gij = g + (static_cast<std::size_t>(i) * n + j) * n;
      double* s = rs.s.data() + i * n;
      double* ds = rs.sDerivative.data() + i * n;
      for (int k = 0; k < n; ++k) {
        s[k] += nq[j] * gij[k];
        ds[k] += dnq[j] * gij[k];
        absSum[static_cast<std::size_t>(k)] += nq[j] * std::fabs(gij[k]);
        absDerivative[static_cast<std::size_t>(k)] += std::fabs(dnq[j]) * std::fabs(gij[k]);
      }
    }
    rs.bound[static_cast<std::size_t>(i)] = *std::max_element(absSum.begin(), absSum.end());
    rs.boundDerivative[static_cast<std::size_t>(i)] = *std::max_element(absDerivative.begin(), absDerivative.end());
  }
}

namespace {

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
double boundFactor(const TraceContext& ctx, double unit) {
  return (2.0 * (ctx.form.size() - 1) + 12.0) * unit + ctx.form.stageError();
}
double rayBound(const TraceContext& ctx, const RowScratch& rs, const double* mp, double unit) {
  const int n = ctx.form.size();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += mp[i] * rs.bound[static_cast<std::size_t>(i)];
  return boundFactor(ctx, unit) * sum * (1.0 + 1e-6); // batch_root.cpp's ContractRays: the same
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
  return certifiedFirstRoot(c.data(), d, clip.lo, clip.hi, bound, {ctx.tolerance, ctx.positionWidth, 400});
}

// ∇g = J^T ∇f at the hit x = L(u, v, w), ∇f from the formula (forward derivatives on the tape,
// double-double), not from G: for the rays G cannot certify (traceExact) and the normals it cannot
// (core/normal_bound.h: near a singular point zoomed in). Returns f(x).
double gradientFromFormula(const expr::Tape& formula, const FrustumMap& map, const PointDD& x, double u, double v,
                           double w, RayAnswer& answer) {
  const DoubleDouble at[3] = {x.x, x.y, x.z};
  DoubleDouble value, grad[3];
  formula.evaluateWithGradient(at, value, grad);
  const glm::dvec3 gradient(static_cast<double>(grad[0]), static_cast<double>(grad[1]), static_cast<double>(grad[2]));
  const glm::dmat3 jac = map.jacobian(u, v, w);
  answer.gu = glm::dot(jac[0], gradient);
  answer.gv = glm::dot(jac[1], gradient);
  answer.gw = glm::dot(jac[2], gradient);
  return static_cast<double>(value);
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
                            {ctx.tolerance / length, ctx.positionWidth / length, 400});
  if (!root.found) return root;
  const DoubleDouble s(root.w);
  const PointDD at{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
  root.w = clip.lo + root.w * length;
  root.next = clip.lo + root.next * length;
  gradientFromFormula(ctx.formula, ctx.map, at, u, v, root.w, answer);
  return root;
}

// c_k = Σ_i M_pi S_ik of ray p of row rs.q into c; returns its bound E_0. Summed in a local
// array, stored once (c and S could alias for all the compiler knows). The row's rays together:
// batch_root.h's contractRays, the same sums.
double contractRay(const TraceContext& ctx, const RowScratch& rs, int p, double* c) {
  const int n = ctx.form.size();
  const double* mp = ctx.columns.row(p);
  std::array<double, kMaxBernsteinDegree + 1> sum; // n entries used: zeroing all 65 cost a tenth of a ray
  std::fill_n(sum.begin(), n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double* s = rs.s.data() + i * n;
    for (int k = 0; k < n; ++k) sum[static_cast<std::size_t>(k)] += mp[i] * s[k];
  }
  std::copy_n(sum.begin(), n, c);
  // The double G is the double-double one rounded (within the unit's budget) when it is kept.
  return rayBound(ctx, rs, mp, WorkingPrecision<double>::unit);
}

Interval rayInterval(const TraceContext& ctx, int p, int q, double from) {
  Interval clip = ctx.map.clipInterval((p + 0.5) / ctx.target.width, (q + 0.5) / ctx.target.height);
  clip.lo = std::max(clip.lo, from);
  return clip;
}

// Bounds on the errors of ∂g/∂u, ∂g/∂v, ∂g/∂w at a root from the double frustum form: each comes
// from G by non-negative weights (M', N' and the ray derivative's differences: Σ_i |M'_pi| and
// d Σ |Δ B| at most 2d), so its error is the coefficients' unit, boundFactor (the contraction's
// rounding and ρ), times the same weights on |G|, plus the evaluation's rounding, (3d + 8) u of
// the same sums (core/normal_bound.h).
glm::dvec3 gradientError(const TraceContext& ctx, const RowScratch& rs, int p) {
  const int n = ctx.form.size(), d = n - 1;
  const double unit = (boundFactor(ctx, WorkingPrecision<double>::unit) + (3.0 * d + 8.0) * 0x1p-53) * (1.0 + 1e-6);
  const double* mp = ctx.columns.row(p);
  const double* dmp = ctx.columns.derivativeRow(p);
  double su = 0.0, sv = 0.0, sw = 0.0;
  for (int i = 0; i < n; ++i) {
    su += std::fabs(dmp[i]) * rs.bound[static_cast<std::size_t>(i)];
    sv += mp[i] * rs.boundDerivative[static_cast<std::size_t>(i)];
    sw += mp[i] * rs.bound[static_cast<std::size_t>(i)];
  }
  return unit * glm::dvec3(su, sv, 2.0 * d * sw);
}

// After the double finder's answer on ray (p, q) (clip, coefficients c): the redo of an
// uncertain one (double-double, then the formula's ray polynomial), and ∇g at the root.
bool resolveRay(const TraceContext& ctx, RowScratch& rs, int p, int q, const Interval& clip, const double* c,
                CertifiedRoot root, RayAnswer& answer, RayCounts& counts) {
  const int d = ctx.form.degree();
  const int n = d + 1;
  const double u = (p + 0.5) / ctx.target.width;
  const double v = (q + 0.5) / ctx.target.height;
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
      answer.touching = exact.touching;
      if (!exact.certain()) ++counts.undecided;
      answer.found = exact.found;
      answer.w = exact.w;
      answer.next = exact.next;
      return exact.found;
    }
  }
  answer.certain = root.certain();
  answer.touching = root.touching;
  answer.next = root.next;
  if (!root.certain()) ++counts.undecided;
  if (!root.found) return false;
  const double w = root.w;

  // ∇g: ∂/∂w from c; ∂/∂u, ∂/∂v from the same contraction with M' and N'.
  std::array<double, kMaxBernsteinDegree + 1> cu, cv; // n entries used
  cpu::contractGradient(n, ctx.columns.row(p), ctx.columns.derivativeRow(p), rs.s.data(), rs.sDerivative.data(),
                        cu.data(), cv.data());
  answer.found = true;
  answer.w = w;
  answer.gu = evaluateBernstein(cu.data(), d, w);
  answer.gv = evaluateBernstein(cv.data(), d, w);
  answer.gw = evaluateBernsteinDerivative(c, d, w);
  if (!normalCertain(ctx.map.jacobian(u, v, w), {answer.gu, answer.gv, answer.gw}, gradientError(ctx, rs, p))) {
    ++counts.normals;
    gradientFromFormula(ctx.formula, ctx.map, extendedFrustumPoint(ctx.map, u, v, w), u, v, w, answer);
  }
  return true;
}

void clearAnswer(RayAnswer& answer) {
  answer.found = false;
  answer.certain = true;
  answer.touching = false;
}

// After firstRootsBatch on rs.batch: the answer of each of the `count` rays (entry r of the
// batch: column answers[r].p of row q), redone where uncertain and with ∇g where found
// (resolveRay).
void resolveBatch(const TraceContext& ctx, RowScratch& rs, int q, RayAnswer* answers, std::size_t count,
                  std::size_t stride, RayCounts& counts) {
  const int n = ctx.form.size();
  const RowBatch& b = rs.batch;
  std::array<double, kMaxBernsteinDegree + 1> c; // n entries copied per ray
  for (std::size_t r = 0; r < count; ++r) {
    RayAnswer& answer = answers[r];
    clearAnswer(answer);
    const Interval& clip = b.clip[r];
    if (clip.empty()) continue;
    ++counts.rays;
    for (int k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] = b.c[static_cast<std::size_t>(k) * stride + r];
    resolveRay(ctx, rs, answer.p, q, clip, c.data(), b.roots[r], answer, counts);
  }
}

} // namespace

void gradientsFromFormula(const expr::Tape& formula, const FrustumMap& map, int width, int height, double within,
                          RayAnswer* rays, std::size_t count) {
  for (std::size_t r = 0; r < count; ++r) {
    RayAnswer& a = rays[r];
    const double u = (a.p + 0.5) / width, v = (a.q + 0.5) / height;
    // The root to double-double first, by Newton's steps on f along the ray (∂g/∂w is f's
    // derivative in w), kept only while they stay within the width the root was certain to
    // (`within` in the world over the ray's length, in w): there the root is isolated, so they
    // tend to it and no other. Why: at high degree the normal turns fast along the ray near the
    // surface, and the CPU renderer takes its normals at its own double-double roots
    // (docs/benchmarks.md, "High degrees in triple-double, and their normals from the formula").
    const double length = glm::length(map.worldFromFrustum(u, v, 1.0) - map.worldFromFrustum(u, v, 0.0));
    const double width0 = length > 0.0 ? within / length : 0.0, start = a.w;
    double w = start;
    double value = gradientFromFormula(formula, map, extendedFrustumPoint(map, u, v, w), u, v, w, a);
    for (int step = 0; step < 4; ++step) {
      const double next = w - value / a.gw;
      if (!(std::fabs(next - start) <= width0) || next == w) break;
      w = next;
      value = gradientFromFormula(formula, map, extendedFrustumPoint(map, u, v, w), u, v, w, a);
    }
    a.w = w;
  }
}

bool traceRay(const TraceContext& ctx, RowScratch& rs, int p, int q, RayAnswer& answer, RayCounts& counts,
              double from) {
  const int d = ctx.form.degree();
  const Interval clip = rayInterval(ctx, p, q, from);
  clearAnswer(answer);
  if (clip.empty()) return false;
  std::array<double, kMaxBernsteinDegree + 1> c; // contractRay writes the n used
  const double bound = contractRay(ctx, rs, p, c.data());
  ++counts.rays;
  const CertifiedRoot root =
      certifiedFirstRoot(c.data(), d, clip.lo, clip.hi, bound, {ctx.tolerance, ctx.positionWidth, 200});
  return resolveRay(ctx, rs, p, q, clip, c.data(), root, answer, counts);
}

void traceRowRays(const TraceContext& ctx, RowScratch& rs, int q, RayAnswer* answers, RayCounts& counts) {
  const int width = ctx.target.width, n = ctx.form.size();
  RowBatch& b = rs.batch;
  const std::size_t stride = static_cast<std::size_t>(ctx.columns.stride);
  b.c.resize(stride * n);
  b.a.resize(stride);
  b.b.resize(stride);
  b.bound.resize(stride);
  b.clip.resize(stride);
  b.roots.resize(stride);
  cpu::contractRays({n, width, stride, rs.s.data(), ctx.columns.transposed.data(), rs.bound.data(),
                     boundFactor(ctx, WorkingPrecision<double>::unit), b.c.data(), b.bound.data()});
  clipIntervalsOfRow(ctx.map, width, ctx.target.height, q, b.clip.data()); // rayInterval's, over SIMD lanes
  for (int p = 0; p < width; ++p) {
    const Interval& clip = b.clip[static_cast<std::size_t>(p)];
    // An empty clip interval: a < b fails, the lanes report no root.
    b.a[static_cast<std::size_t>(p)] = clip.empty() ? 0.0 : clip.lo;
    b.b[static_cast<std::size_t>(p)] = clip.empty() ? 0.0 : clip.hi;
  }
  cpu::firstRootsBatch({n - 1, width, static_cast<int>(stride), b.c.data(), b.a.data(), b.b.data(), b.bound.data()},
                       {ctx.tolerance, ctx.positionWidth, 200}, b.roots.data());
  for (int p = 0; p < width; ++p) {
    answers[p].p = p;
    answers[p].q = q;
  }
  resolveBatch(ctx, rs, q, answers, static_cast<std::size_t>(width), stride, counts);
}

void traceRaysOfRow(const TraceContext& ctx, RowScratch& rs, int q, RayAnswer* rays, std::size_t count,
                    RayCounts& counts) {
  const int n = ctx.form.size();
  RowBatch& b = rs.batch;
  const std::size_t stride = (count + 15) / 16 * 16; // whole vectors: the lanes past count have no interval
  b.c.assign(stride * n, 0.0);
  b.a.assign(stride, 0.0);
  b.b.assign(stride, 0.0);
  b.bound.assign(stride, 0.0);
  b.clip.resize(stride);
  b.roots.resize(stride);
  std::array<double, kMaxBernsteinDegree + 1> c; // n entries used per ray
  for (std::size_t r = 0; r < count; ++r) {
    const Interval clip = rayInterval(ctx, rays[r].p, q, 0.0);
    b.clip[r] = clip;
    if (clip.empty()) continue;
    b.bound[r] = contractRay(ctx, rs, rays[r].p, c.data());
    for (int k = 0; k < n; ++k) b.c[static_cast<std::size_t>(k) * stride + r] = c[static_cast<std::size_t>(k)];
    b.a[r] = clip.lo;
    b.b[r] = clip.hi;
  }
  cpu::firstRootsBatch({n - 1, static_cast<int>(count), static_cast<int>(stride), b.c.data(), b.a.data(), b.b.data(),
                        b.bound.data()},
                       {ctx.tolerance, ctx.positionWidth, 200}, b.roots.data());
  resolveBatch(ctx, rs, q, rays, count, stride, counts);
}

void runOnThreads(int threads, const std::function<void()>& worker) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

int threadsFor(std::size_t work) {
  return static_cast<int>(std::clamp<std::size_t>(work, 1, std::max(1u, std::thread::hardware_concurrency())));
}

PixelHit worldHit(const TraceContext& ctx, int p, int q, const RayAnswer& a) {
  PixelHit hit;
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
  return hit;
}

} // namespace sc::cpu
