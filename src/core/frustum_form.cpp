#include "core/frustum_form.h"

#include "core/bernstein.h"
#include "core/expr/polynomial.h"

#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace sc {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Ω^-1 by Gauss-Jordan elimination with partial pivoting in long double: the inverse's own
// rounding then stays far below the double rounding of F and G.
Collocation buildCollocation(int d) {
  const int n = d + 1;
  std::vector<long double> a(static_cast<std::size_t>(n * n)), inv(static_cast<std::size_t>(n * n), 0.0L);
  const auto at = [n](std::vector<long double>& m, int r, int c) -> long double& { return m[static_cast<std::size_t>(r * n + c)]; };
  std::vector<long double> basis(static_cast<std::size_t>(n));
  double normOmega = 0.0;
  for (int p = 0; p < n; ++p) {
    bernsteinBasis<long double>(d, static_cast<long double>(chebyshevNode(d, p)), basis.data());
    double rowSum = 0.0;
    for (int i = 0; i < n; ++i) {
      at(a, p, i) = basis[static_cast<std::size_t>(i)];
      rowSum += static_cast<double>(std::fabs(basis[static_cast<std::size_t>(i)]));
    }
    normOmega = std::max(normOmega, rowSum);
    at(inv, p, p) = 1.0L;
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(at(a, r, col)) > std::fabs(at(a, pivot, col))) pivot = r;
    for (int c = 0; c < n; ++c) {
      std::swap(at(a, col, c), at(a, pivot, c));
      std::swap(at(inv, col, c), at(inv, pivot, c));
    }
    const long double diag = at(a, col, col);
    for (int c = 0; c < n; ++c) {
      at(a, col, c) /= diag;
      at(inv, col, c) /= diag;
    }
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const long double factor = at(a, r, col);
      if (factor == 0.0L) continue;
      for (int c = 0; c < n; ++c) {
        at(a, r, c) -= factor * at(a, col, c);
        at(inv, r, c) -= factor * at(inv, col, c);
      }
    }
  }
  Collocation result;
  result.degree = d;
  result.inverse.resize(static_cast<std::size_t>(n * n));
  double normInverse = 0.0;
  for (int r = 0; r < n; ++r) {
    double rowSum = 0.0;
    for (int c = 0; c < n; ++c) {
      result.inverse[static_cast<std::size_t>(r * n + c)] = static_cast<double>(at(inv, r, c));
      rowSum += static_cast<double>(std::fabs(at(inv, r, c)));
    }
    normInverse = std::max(normInverse, rowSum);
  }
  result.condition = normOmega * normInverse;
  return result;
}

// out[a][j][c] = Σ_b m[j][b] in[a][b][c] for a < outer, c < inner: a mode product along the
// middle index of a tensor seen as (outer, n, inner). Inner loop contiguous (vectorizes).
void modeProduct(const double* m, const double* in, double* out, int outer, int n, int inner) {
  for (int a = 0; a < outer; ++a)
    for (int j = 0; j < n; ++j) {
      double* o = out + (static_cast<std::size_t>(a) * n + j) * inner;
      for (int c = 0; c < inner; ++c) o[c] = 0.0;
      for (int b = 0; b < n; ++b) {
        const double mjb = m[j * n + b];
        const double* src = in + (static_cast<std::size_t>(a) * n + b) * inner;
        for (int c = 0; c < inner; ++c) o[c] += mjb * src[c];
      }
    }
}

// Along the last index: out[a][k] = Σ_r m[k][r] in[a][r] (dot products, contiguous in r).
void modeProductLast(const double* m, const double* in, double* out, int outer, int n) {
  for (int a = 0; a < outer; ++a) {
    const double* src = in + static_cast<std::size_t>(a) * n;
    double* o = out + static_cast<std::size_t>(a) * n;
    for (int k = 0; k < n; ++k) {
      double s = 0.0;
      for (int r = 0; r < n; ++r) s += m[k * n + r] * src[r];
      o[k] = s;
    }
  }
}

} // namespace

const Collocation& collocation(int degree) {
  if (degree < 1 || degree > expr::kMaxDegree) throw std::out_of_range("collocation degree out of range");
  static std::array<Collocation, expr::kMaxDegree + 1> cache;
  static std::array<std::once_flag, expr::kMaxDegree + 1> once;
  std::call_once(once[static_cast<std::size_t>(degree)], [&] { cache[static_cast<std::size_t>(degree)] = buildCollocation(degree); });
  return cache[static_cast<std::size_t>(degree)];
}

void FrustumForm::compute(const expr::Tape& formula, const FrustumMap& map, int degree) {
  const Collocation& omega = collocation(degree);
  m_degree = degree;
  const int n = degree + 1;
  const std::size_t total = static_cast<std::size_t>(n) * n * n;

  // Sample F at L(x_p, x_q, x_r). L is affine in w, so each (p, q) line is near + w (far - near).
  const auto t0 = Clock::now();
  m_x.resize(total);
  m_y.resize(total);
  m_z.resize(total);
  m_samples.resize(total);
  std::size_t idx = 0;
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q) {
      const glm::dvec3 nearP = map.nearPoint(chebyshevNode(degree, p), chebyshevNode(degree, q));
      const glm::dvec3 dir = map.farPoint(chebyshevNode(degree, p), chebyshevNode(degree, q)) - nearP;
      for (int r = 0; r < n; ++r, ++idx) {
        const double w = chebyshevNode(degree, r);
        const glm::dvec3 point = nearP + w * dir;
        m_x[idx] = point.x;
        m_y[idx] = point.y;
        m_z[idx] = point.z;
      }
    }
  formula.evaluateBatch(m_x.data(), m_y.data(), m_z.data(), m_samples.data(), total);
  m_sampleScale = 0.0;
  for (double s : m_samples) m_sampleScale = std::max(m_sampleScale, std::fabs(s));
  m_timing.sampleSeconds = secondsSince(t0);

  // G = F ×3 Ω^-1 ×2 Ω^-1 ×1 Ω^-1 (the order does not change the result, only the rounding).
  const auto t1 = Clock::now();
  m_g.resize(total);
  m_scratch.resize(total);
  const double* inv = omega.inverse.data();
  modeProductLast(inv, m_samples.data(), m_scratch.data(), n * n, n); // along w (r -> k)
  modeProduct(inv, m_scratch.data(), m_g.data(), n, n, n);            // along v (q -> j)
  modeProduct(inv, m_g.data(), m_scratch.data(), 1, n, n * n);        // along u (p -> i)
  m_g.swap(m_scratch);
  m_timing.coefficientSeconds = secondsSince(t1);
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
