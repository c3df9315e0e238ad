#include "core/frustum_form.h"

#include "core/bernstein.h"
#include "core/expr/polynomial.h"
#include "core/ray_polynomial.h"
#include "core/timing.h"
#include "core/triple_products.h"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace sc {
namespace {

using Quad = __float128;

// Pn(u,v) = E + n F + (2u-1) wn R + (1-2v) hn U (Pf likewise, far) in double-double (or
// triple-double), one axis, from su = 2u - 1 and sv = 1 - 2v: L = Pn + w (Pf - Pn) as the
// extended stage samples it.
template <class Real> Real rectangleOf(const FrustumMap& map, bool far, Real su, Real sv, int axis) {
  const double depth = far ? map.farDistance() : map.nearDistance();
  const double halfW = far ? map.farHalfWidth() : map.nearHalfWidth();
  const double halfH = far ? map.farHalfHeight() : map.nearHalfHeight();
  return Real(map.eye()[axis]) + Real(depth) * Real(map.forward()[axis]) + su * Real(halfW) * Real(map.right()[axis]) +
         sv * Real(halfH) * Real(map.up()[axis]);
}

PointDD rectanglePointDD(const FrustumMap& map, bool far, double u, double v) {
  const DoubleDouble su = DoubleDouble(2.0) * DoubleDouble(u) - DoubleDouble(1.0);
  const DoubleDouble sv = DoubleDouble(1.0) - DoubleDouble(2.0) * DoubleDouble(v);
  return {rectangleOf(map, far, su, sv, 0), rectangleOf(map, far, su, sv, 1), rectangleOf(map, far, su, sv, 2)};
}

} // namespace

PointDD extendedFrustumPoint(const FrustumMap& map, double u, double v, double w) {
  const PointDD n = rectanglePointDD(map, false, u, v), f = rectanglePointDD(map, true, u, v);
  const DoubleDouble t(w);
  return {n.x + t * (f.x - n.x), n.y + t * (f.y - n.y), n.z + t * (f.z - n.z)};
}

namespace {
Quad magnitude(Quad v) { return v < 0 ? -v : v; }
double magnitude(const TripleDouble& v) { return std::fabs(v.x0); }

// Ω^-1 by Gauss-Jordan elimination with partial pivoting in `Real`: binary128 for the
// double-double stage, triple-double from kTripleDoubleDegree. With cond(Ω) ~ 1e12 at d = 40
// binary128 leaves ~1e-22, which alone kept ρ above 1e-16 there (docs/method.md §8); triple-double
// ~1e-36. The nodes are the doubles the sampler uses: Ω is exact for the points sampled.
template <class Real> std::vector<Real> collocationInverse(int d) {
  const int n = d + 1;
  const auto idx = [n](int r, int c) { return static_cast<std::size_t>(r * n + c); };
  std::vector<Real> a(static_cast<std::size_t>(n * n)), inv(static_cast<std::size_t>(n * n), Real(0.0));
  std::vector<Real> basis(static_cast<std::size_t>(n));
  for (int p = 0; p < n; ++p) {
    bernsteinBasis<Real>(d, static_cast<Real>(chebyshevNode(d, p)), basis.data());
    for (int i = 0; i < n; ++i) a[idx(p, i)] = basis[static_cast<std::size_t>(i)];
    inv[idx(p, p)] = Real(1.0);
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r)
      if (magnitude(a[idx(r, col)]) > magnitude(a[idx(pivot, col)])) pivot = r;
    for (int c = 0; c < n; ++c) {
      std::swap(a[idx(col, c)], a[idx(pivot, c)]);
      std::swap(inv[idx(col, c)], inv[idx(pivot, c)]);
    }
    const Real diag = a[idx(col, col)];
    for (int c = 0; c < n; ++c) {
      a[idx(col, c)] = a[idx(col, c)] / diag;
      inv[idx(col, c)] = inv[idx(col, c)] / diag;
    }
    for (int r = 0; r < n; ++r) {
      const Real factor = a[idx(r, col)];
      if (r == col || magnitude(factor) == 0.0) continue;
      for (int c = 0; c < n; ++c) {
        a[idx(r, c)] = a[idx(r, c)] - factor * a[idx(col, c)];
        inv[idx(r, c)] = inv[idx(r, c)] - factor * inv[idx(col, c)];
      }
    }
  }
  return inv;
}

Collocation buildCollocation(int d) {
  const int n = d + 1;
  const auto idx = [n](int r, int c) { return static_cast<std::size_t>(r * n + c); };
  double normOmega = 0.0;
  std::vector<double> basis(static_cast<std::size_t>(n));
  for (int p = 0; p < n; ++p) {
    bernsteinBasis(d, chebyshevNode(d, p), basis.data());
    double rowSum = 0.0;
    for (double b : basis) rowSum += std::fabs(b);
    normOmega = std::max(normOmega, rowSum);
  }
  const std::vector<Quad> inv = collocationInverse<Quad>(d);
  Collocation result;
  result.degree = d;
  result.inverse.resize(static_cast<std::size_t>(n * n));
  result.inverseLo.resize(static_cast<std::size_t>(n * n));
  double normInverse = 0.0;
  for (int r = 0; r < n; ++r) {
    double rowSum = 0.0;
    for (int c = 0; c < n; ++c) {
      const Quad v = inv[idx(r, c)];
      const double hi = static_cast<double>(v);
      result.inverse[idx(r, c)] = hi;
      result.inverseLo[idx(r, c)] = static_cast<double>(v - static_cast<Quad>(hi));
      rowSum += std::fabs(hi);
    }
    normInverse = std::max(normInverse, rowSum);
  }
  result.condition = normOmega * normInverse;
  if (d >= kTripleDoubleDegree) result.inverseTriple = collocationInverse<TripleDouble>(d);
  return result;
}

// out[a][j][c] = Σ_b m[j][b] in[a][b][c] for a < outer, c < inner: a mode product along the
// middle index of a tensor seen as (outer, n, inner). Inner loop contiguous (vectorizes).
template <class Real, class Matrix>
void modeProduct(const Matrix& m, const Real* in, Real* out, int outer, int n, int inner) {
  for (int a = 0; a < outer; ++a)
    for (int j = 0; j < n; ++j) {
      Real* o = out + (static_cast<std::size_t>(a) * n + j) * inner;
      for (int c = 0; c < inner; ++c) o[c] = Real(0.0);
      for (int b = 0; b < n; ++b) {
        const Real mjb = m(j * n + b);
        const Real* src = in + (static_cast<std::size_t>(a) * n + b) * inner;
        for (int c = 0; c < inner; ++c) o[c] += mjb * src[c];
      }
    }
}

// Bernstein coefficients of degree m raised to degree d: c'_k = (k c_(k-1) + (m+1-k) c_k) / (m+1)
// per step (convex weights).
std::array<DoubleDouble, kMaxBernsteinDegree + 1> elevated(std::array<DoubleDouble, kMaxBernsteinDegree + 1> c, int m,
                                                           int d) {
  for (; m < d; ++m) {
    std::array<DoubleDouble, kMaxBernsteinDegree + 1> up{};
    for (int k = 0; k <= m + 1; ++k) {
      const DoubleDouble left = k > 0 ? c[static_cast<std::size_t>(k - 1)] * DoubleDouble(k) : DoubleDouble();
      const DoubleDouble right = k <= m ? c[static_cast<std::size_t>(k)] * DoubleDouble(m + 1 - k) : DoubleDouble();
      up[static_cast<std::size_t>(k)] = (left + right) / DoubleDouble(m + 1);
    }
    c = up;
  }
  return c;
}

// Along the last index: out[a][k] = Σ_r m[k][r] in[a][r] (dot products, contiguous in r).
template <class Real, class Matrix> void modeProductLast(const Matrix& m, const Real* in, Real* out, int outer, int n) {
  for (int a = 0; a < outer; ++a) {
    const Real* src = in + static_cast<std::size_t>(a) * n;
    Real* o = out + static_cast<std::size_t>(a) * n;
    for (int k = 0; k < n; ++k) {
      Real s = Real(0.0);
      for (int r = 0; r < n; ++r) s += m(k * n + r) * src[r];
      o[k] = s;
    }
  }
}

} // namespace

const Collocation& collocation(int degree) {
  if (degree < 1 || degree > expr::kMaxDegree) throw std::out_of_range("collocation degree out of range");
  static std::array<Collocation, expr::kMaxDegree + 1> cache;
  static std::array<std::once_flag, expr::kMaxDegree + 1> once;
  std::call_once(once[static_cast<std::size_t>(degree)],
                 [&] { cache[static_cast<std::size_t>(degree)] = buildCollocation(degree); });
  return cache[static_cast<std::size_t>(degree)];
}

void FrustumForm::compute(const expr::Tape& formula, const FrustumMap& map, int degree, bool extendedRequested) {
  const Collocation& omega = collocation(degree);
  m_degree = degree;
  const bool extended = extendedRequested || degree >= kExtendedPrecisionDegree;
  const bool triple = degree >= kTripleDoubleDegree;
  if (!extended) m_gExtended.clear();
  const auto t0 = Clock::now();
  if (triple) sampleTriple(formula, map);
  else if (extended) sampleExtended(formula, map);
  else sampleDouble(formula, map);
  m_timing.sampleSeconds = secondsSince(t0);
  const auto t1 = Clock::now();
  if (triple) coefficientsTriple(omega);
  else if (extended) coefficientsExtended(omega);
  else coefficientsDouble(omega);
  m_timing.coefficientSeconds = secondsSince(t1);
  m_largest = 0.0;
  for (double g : m_g) m_largest = std::max(m_largest, std::fabs(g));
  m_spread = m_sampleScale > 0.0 ? m_largest / m_sampleScale : 0.0;
  m_stageError = extended ? measuredStageError(formula, map) : std::numeric_limits<double>::infinity();
}

// The double-double stage's error in the rays it gives, measured (docs/method.md §8), relative
// to each ray's scale A(u, v) = max_k Σ_ij B_i(u) B_j(v) |g_ijk| (rayScale): on a
// kStageProbes x kStageProbes grid of rays spanning the image, corners included, c_k from the
// extended G against the same ray's polynomial on w ∈ [0, 1] by Bernstein arithmetic on the tape,
// exact to its own rigorous bound (core/ray_polynomial.h). ρ = kStageMargin times the largest
// (|ĉ_k − c_k| + that bound) / A, and never below 2^-104 (G's own rounding to double-double).
// Why measured and not derived: a derivation has to go through Ω^-1 along three axes, a factor
// up to ‖Ω^-1‖^3 ~ 10^36 at d = 40, and overshoots by many orders. Why relative: the error comes
// from rounding the samples, so it scales with |f| where the ray runs (largest at the frustum's
// corners); an absolute bound taken there leaves the rays through the surface undecided.
// Why a margin of 16: the rays' errors vary smoothly with the pixel (G's error contracted with
// weights that move slowly); over every ray of a 16 x 16 image, for Chmutov's T_12..T_40 and
// x^d + y^d + z^d + xyz - 1, they stay within 0.25 of ρ A (tests/ray_polynomial_test.cpp,
// FrustumForm.MeasuredStageErrorBoundsEveryRay, prints it), where a margin of 4 was exceeded.
double FrustumForm::measuredStageError(const expr::Tape& formula, const FrustumMap& map) const {
  const int n = size(), d = m_degree;
  RayPolynomialBuilder exact(formula);
  double worst = 0.0;
  std::array<DoubleDouble, kMaxBernsteinDegree + 1> c{};
  const int probes = d >= kExtendedPrecisionDegree ? kStageProbes : kStageProbesLowDegree;
  for (int a = 0; a < probes; ++a)
    for (int b = 0; b < probes; ++b) {
      const double u = a / (probes - 1.0), v = b / (probes - 1.0);
      // The line the stage sampled, in double-double (its ends rounded to double would move
      // the ray by ~1e-16, which shows as ~1e-15 of the ray's size in c).
      const RayPolynomial r = exact.build(extendedFrustumPoint(map, u, v, 0.0), extendedFrustumPoint(map, u, v, 1.0));
      if (r.degree < 0 || r.degree > d) return std::numeric_limits<double>::infinity();
      const std::array<DoubleDouble, kMaxBernsteinDegree + 1> rc = elevated(r.c, r.degree, d);
      extendedRay(u, v, c.data());
      double difference = 0.0;
      for (int k = 0; k < n; ++k)
        difference =
            std::max(difference,
                     std::fabs(static_cast<double>(c[static_cast<std::size_t>(k)] - rc[static_cast<std::size_t>(k)])));
      const double scale = rayScale(u, v);
      if (difference + r.bound == 0.0) continue;
      if (!(scale > 0.0)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, (difference + r.bound) / scale);
    }
  return std::max(0x1p-104, kStageMargin * worst);
}

double FrustumForm::rayScale(double u, double v) const {
  const int n = size();
  std::array<double, kMaxBernsteinDegree + 1> bu{}, bv{}, sum{};
  bernsteinBasis(m_degree, u, bu.data());
  bernsteinBasis(m_degree, v, bv.data());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double w = bu[static_cast<std::size_t>(i)] * bv[static_cast<std::size_t>(j)];
      const double* gij = m_g.data() + (static_cast<std::size_t>(i) * n + j) * n;
      for (int k = 0; k < n; ++k) sum[static_cast<std::size_t>(k)] += w * std::fabs(gij[k]);
    }
  return *std::max_element(sum.begin(), sum.begin() + n);
}

// F at L(x_p, x_q, x_r). L is affine in w, so each (p, q) line is near + w (far - near).
void FrustumForm::sampleDouble(const expr::Tape& formula, const FrustumMap& map) {
  const int n = size();
  const std::size_t total = static_cast<std::size_t>(n) * n * n;
  m_x.resize(total);
  m_y.resize(total);
  m_z.resize(total);
  m_samples.resize(total);
  std::size_t idx = 0;
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q) {
      const glm::dvec3 nearP = map.nearPoint(chebyshevNode(m_degree, p), chebyshevNode(m_degree, q));
      const glm::dvec3 dir = map.farPoint(chebyshevNode(m_degree, p), chebyshevNode(m_degree, q)) - nearP;
      for (int r = 0; r < n; ++r, ++idx) {
        const glm::dvec3 point = nearP + chebyshevNode(m_degree, r) * dir;
        m_x[idx] = point.x;
        m_y[idx] = point.y;
        m_z[idx] = point.z;
      }
    }
  formula.evaluateBatch(m_x.data(), m_y.data(), m_z.data(), m_samples.data(), total);
  m_sampleScale = 0.0;
  for (double s : m_samples) m_sampleScale = std::max(m_sampleScale, std::fabs(s));
}

namespace {

// The nodes L(x_p, x_q, x_r) in `Real` (double-double or triple-double): the node coordinates,
// L and the formula all carry the extended precision, so the samples are those of the exact
// nodes (the doubles chebyshevNode returns).
template <class Real>
void frustumNodes(const FrustumMap& map, int d, std::vector<Real>& x, std::vector<Real>& y, std::vector<Real>& z) {
  const int n = d + 1;
  const std::size_t total = static_cast<std::size_t>(n) * n * n;
  x.resize(total);
  y.resize(total);
  z.resize(total);
  std::size_t idx = 0;
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q) {
      const Real su = Real(2.0) * Real(chebyshevNode(d, p)) - Real(1.0);
      const Real sv = Real(1.0) - Real(2.0) * Real(chebyshevNode(d, q));
      Real nearP[3], dir[3];
      for (int a = 0; a < 3; ++a) {
        nearP[a] = rectangleOf(map, false, su, sv, a);
        dir[a] = rectangleOf(map, true, su, sv, a) - nearP[a];
      }
      for (int r = 0; r < n; ++r, ++idx) {
        const Real w(chebyshevNode(d, r));
        x[idx] = nearP[0] + w * dir[0];
        y[idx] = nearP[1] + w * dir[1];
        z[idx] = nearP[2] + w * dir[2];
      }
    }
}

} // namespace

void FrustumForm::sampleExtended(const expr::Tape& formula, const FrustumMap& map) {
  frustumNodes(map, m_degree, m_xDD, m_yDD, m_zDD);
  m_samplesDD.resize(m_xDD.size());
  formula.evaluateBatch(m_xDD.data(), m_yDD.data(), m_zDD.data(), m_samplesDD.data(), m_xDD.size());
  m_sampleScale = 0.0;
  for (const DoubleDouble& s : m_samplesDD) m_sampleScale = std::max(m_sampleScale, std::fabs(s.hi));
}

void FrustumForm::sampleTriple(const expr::Tape& formula, const FrustumMap& map) {
  frustumNodes(map, m_degree, m_xTD, m_yTD, m_zTD);
  const std::size_t total = m_xTD.size();
  m_fTD.resize(total);
  formula.evaluateBatch(m_xTD.data(), m_yTD.data(), m_zTD.data(), m_fTD.data(), total);
  m_samplesTD.resize(total);
  m_sampleScale = 0.0;
  for (std::size_t i = 0; i < total; ++i) {
    m_samplesTD.set(i, m_fTD[i]);
    m_sampleScale = std::max(m_sampleScale, std::fabs(m_fTD[i].x0));
  }
}

// G = F ×3 Ω^-1 ×2 Ω^-1 ×1 Ω^-1 (the order does not change the result, only the rounding).
void FrustumForm::coefficientsDouble(const Collocation& omega) {
  const int n = size();
  const std::size_t total = static_cast<std::size_t>(n) * n * n;
  m_g.resize(total);
  m_scratch.resize(total);
  const auto inv = [&](int i) { return omega.inverse[static_cast<std::size_t>(i)]; };
  modeProductLast(inv, m_samples.data(), m_scratch.data(), n * n, n); // along w (r -> k)
  modeProduct(inv, m_scratch.data(), m_g.data(), n, n, n);            // along v (q -> j)
  modeProduct(inv, m_g.data(), m_scratch.data(), 1, n, n * n);        // along u (p -> i)
  m_g.swap(m_scratch);
}

void FrustumForm::coefficientsExtended(const Collocation& omega) {
  const int n = size();
  const std::size_t total = static_cast<std::size_t>(n) * n * n;
  m_gDD.resize(total);
  m_scratchDD.resize(total);
  const auto inv = [&](int i) {
    return DoubleDouble(omega.inverse[static_cast<std::size_t>(i)], omega.inverseLo[static_cast<std::size_t>(i)]);
  };
  modeProductLast(inv, m_samplesDD.data(), m_scratchDD.data(), n * n, n);
  modeProduct(inv, m_scratchDD.data(), m_gDD.data(), n, n, n);
  modeProduct(inv, m_gDD.data(), m_scratchDD.data(), 1, n, n * n);
  m_g.resize(total);
  for (std::size_t i = 0; i < total; ++i) m_g[i] = static_cast<double>(m_scratchDD[i]);
  m_gExtended.swap(m_scratchDD);
}

// The same in triple-double (core/triple_products.cpp), G then rounded to double-double and
// to double. On both cores where there are two: it is most of the stage's time from degree 37.
void FrustumForm::coefficientsTriple(const Collocation& omega) {
  const int n = size();
  const int threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  tripleModeProducts(omega.inverseTriple, n, m_samplesTD, m_scratchTD, threads);
  const std::size_t total = m_samplesTD.size();
  m_g.resize(total);
  m_gExtended.resize(total);
  for (std::size_t i = 0; i < total; ++i) {
    const TripleDouble g = m_samplesTD[i];
    m_gExtended[i] = static_cast<DoubleDouble>(g);
    m_g[i] = static_cast<double>(g);
  }
}

void FrustumForm::extendedRay(double u, double v, DoubleDouble* c) const {
  const int n = size();
  std::array<DoubleDouble, kMaxBernsteinDegree + 1> bu{}, bv{};
  bernsteinBasis<DoubleDouble>(m_degree, DoubleDouble(u), bu.data());
  bernsteinBasis<DoubleDouble>(m_degree, DoubleDouble(v), bv.data());
  for (int k = 0; k < n; ++k) c[k] = DoubleDouble();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const DoubleDouble w = bu[static_cast<std::size_t>(i)] * bv[static_cast<std::size_t>(j)];
      const DoubleDouble* gij = m_gExtended.data() + (static_cast<std::size_t>(i) * n + j) * n;
      for (int k = 0; k < n; ++k) c[k] += w * gij[k];
    }
}

double FrustumForm::evaluate(double u, double v, double w) const {
  const int n = size();
  std::array<double, kMaxBernsteinDegree + 1> bu{}, bv{}, bw{};
  bernsteinBasis(m_degree, u, bu.data());
  bernsteinBasis(m_degree, v, bv.data());
  bernsteinBasis(m_degree, w, bw.data());
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double inner = 0.0;
      for (int k = 0; k < n; ++k) inner += coefficient(i, j, k) * bw[static_cast<std::size_t>(k)];
      sum += bu[static_cast<std::size_t>(i)] * bv[static_cast<std::size_t>(j)] * inner;
    }
  return sum;
}

PixelBasis makePixelBasis(int count, int degree) {
  PixelBasis b;
  b.count = count;
  b.degree = degree;
  const std::size_t n = static_cast<std::size_t>(degree + 1);
  b.value.resize(static_cast<std::size_t>(count) * n);
  b.derivative.resize(static_cast<std::size_t>(count) * n);
  for (int p = 0; p < count; ++p) {
    const double t = (p + 0.5) / count;
    bernsteinBasis(degree, t, b.value.data() + p * n);
    bernsteinDerivativeBasis(degree, t, b.derivative.data() + p * n);
  }
  b.stride = (count + 15) / 16 * 16;
  b.transposed.assign(n * b.stride, 0.0);
  for (int p = 0; p < count; ++p)
    for (std::size_t i = 0; i < n; ++i) b.transposed[i * b.stride + p] = b.value[p * n + i];
  return b;
}

} // namespace sc
