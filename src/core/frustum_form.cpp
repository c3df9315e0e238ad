#include "core/frustum_form.h"

#include "core/bernstein.h"
#include "core/expr/polynomial.h"
#include "core/timing.h"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace sc {
namespace {

using Quad = __float128;
Quad absQ(Quad v) { return v < 0 ? -v : v; }

// Ω^-1 by Gauss-Jordan elimination with partial pivoting in binary128: with cond(Ω) ~ 1e12 at
// d = 40 the inverse is still good to ~1e-22, far below the double-double CPU stage's noise.
Collocation buildCollocation(int d) {
  const int n = d + 1;
  const auto idx = [n](int r, int c) { return static_cast<std::size_t>(r * n + c); };
  std::vector<Quad> a(static_cast<std::size_t>(n * n)), inv(static_cast<std::size_t>(n * n), Quad(0));
  std::vector<Quad> basis(static_cast<std::size_t>(n));
  double normOmega = 0.0;
  for (int p = 0; p < n; ++p) {
    // The node as the double the sampler uses: Ω is exact for the points actually sampled.
    bernsteinBasis<Quad>(d, static_cast<Quad>(chebyshevNode(d, p)), basis.data());
    double rowSum = 0.0;
    for (int i = 0; i < n; ++i) {
      a[idx(p, i)] = basis[static_cast<std::size_t>(i)];
      rowSum += static_cast<double>(absQ(basis[static_cast<std::size_t>(i)]));
    }
    normOmega = std::max(normOmega, rowSum);
    inv[idx(p, p)] = Quad(1);
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r)
      if (absQ(a[idx(r, col)]) > absQ(a[idx(pivot, col)])) pivot = r;
    for (int c = 0; c < n; ++c) {
      std::swap(a[idx(col, c)], a[idx(pivot, c)]);
      std::swap(inv[idx(col, c)], inv[idx(pivot, c)]);
    }
    const Quad diag = a[idx(col, col)];
    for (int c = 0; c < n; ++c) {
      a[idx(col, c)] /= diag;
      inv[idx(col, c)] /= diag;
    }
    for (int r = 0; r < n; ++r) {
      const Quad factor = a[idx(r, col)];
      if (r == col || factor == Quad(0)) continue;
      for (int c = 0; c < n; ++c) {
        a[idx(r, c)] -= factor * a[idx(col, c)];
        inv[idx(r, c)] -= factor * inv[idx(col, c)];
      }
    }
  }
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
  if (!extended) m_gExtended.clear();
  const auto t0 = Clock::now();
  if (extended) sampleExtended(formula, map);
  else sampleDouble(formula, map);
  m_timing.sampleSeconds = secondsSince(t0);
  const auto t1 = Clock::now();
  if (extended) coefficientsExtended(omega);
  else coefficientsDouble(omega);
  m_timing.coefficientSeconds = secondsSince(t1);
  double largest = 0.0;
  for (double g : m_g) largest = std::max(largest, std::fabs(g));
  m_spread = m_sampleScale > 0.0 ? largest / m_sampleScale : 0.0;
  // Double-double's error, assumed 2^-96 max|G| (FrustumForm::stageError says why). Scaling the
  // double stage's measured error by the ratio of units (2^-53) instead, as first-order error
  // analysis suggests, overshoots by many orders from degree ~20 (Chmutov T_28: it predicts 8e8
  // where the pictures, checked against the exact oracle, are right; T_20: 2e-4, leaving 67%
  // of the rays undecided).
  m_stageError = extended ? 0x1p-96 * largest : std::numeric_limits<double>::infinity();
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

// The same in double-double: the node coordinates, L and the formula all carry ~106 bits, so
// the samples are those of the exact nodes (the doubles chebyshevNode returns).
void FrustumForm::sampleExtended(const expr::Tape& formula, const FrustumMap& map) {
  using DD = DoubleDouble;
  const int n = size();
  const std::size_t total = static_cast<std::size_t>(n) * n * n;
  m_xDD.resize(total);
  m_yDD.resize(total);
  m_zDD.resize(total);
  m_samplesDD.resize(total);
  // Pn(u,v) = E + n F + (2u-1) wn R + (1-2v) hn U, Pf likewise; L = Pn + w (Pf - Pn).
  const auto rectangle = [&](double depth, double halfW, double halfH, DD su, DD sv, int axis) {
    return DD(map.eye()[axis]) + DD(depth) * DD(map.forward()[axis]) + su * DD(halfW) * DD(map.right()[axis]) +
           sv * DD(halfH) * DD(map.up()[axis]);
  };
  std::size_t idx = 0;
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q) {
      const DD su = DD(2.0) * DD(chebyshevNode(m_degree, p)) - DD(1.0);
      const DD sv = DD(1.0) - DD(2.0) * DD(chebyshevNode(m_degree, q));
      DD nearP[3], dir[3];
      for (int a = 0; a < 3; ++a) {
        nearP[a] = rectangle(map.nearDistance(), map.nearHalfWidth(), map.nearHalfHeight(), su, sv, a);
        dir[a] = rectangle(map.farDistance(), map.farHalfWidth(), map.farHalfHeight(), su, sv, a) - nearP[a];
      }
      for (int r = 0; r < n; ++r, ++idx) {
        const DD w(chebyshevNode(m_degree, r));
        m_xDD[idx] = nearP[0] + w * dir[0];
        m_yDD[idx] = nearP[1] + w * dir[1];
        m_zDD[idx] = nearP[2] + w * dir[2];
      }
    }
  formula.evaluateBatch(m_xDD.data(), m_yDD.data(), m_zDD.data(), m_samplesDD.data(), total);
  m_sampleScale = 0.0;
  for (const DD& s : m_samplesDD) m_sampleScale = std::max(m_sampleScale, std::fabs(s.hi));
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
  return b;
}

} // namespace sc
