// The numerics of the singular points' search (core/singular_numerics.h). GL-free.
#include "core/singular_numerics.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sc::singular {
namespace {

// Outward by a few ulps and an absolute floor, so that the sums below stay enclosures.
Interval widened(Interval v, double floor = 0.0) {
  const double slack = 4.0 * kUnit * std::max(std::fabs(v.lo), std::fabs(v.hi)) + floor;
  return {v.lo - slack, v.hi + slack};
}

Interval powerOf(Interval x, int k) {
  if (k == 0) return {1.0, 1.0};
  const double a = std::pow(x.lo, k), b = std::pow(x.hi, k);
  if (k % 2 == 0 && x.lo <= 0.0 && x.hi >= 0.0) return widened({0.0, std::max(a, b)});
  return widened({std::min(a, b), std::max(a, b)});
}

Interval times(Interval a, Interval b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return widened({*std::min_element(p, p + 4), *std::max_element(p, p + 4)});
}

} // namespace

// p over the box [lo, hi] (a point where lo = hi), with the coefficients' own error.
Interval evaluate(const Poly& p, const glm::dvec3& lo, const glm::dvec3& hi, int degree) {
  std::array<std::vector<Interval>, 3> powers;
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k <= degree; ++k) powers[static_cast<std::size_t>(a)].push_back(powerOf({lo[a], hi[a]}, k));
  double slo = 0.0, shi = 0.0, size = 0.0;
  for (const Term& t : p) {
    const Interval x = times(times(powers[0][static_cast<std::size_t>(t.e[0])], powers[1][static_cast<std::size_t>(t.e[1])]),
                             powers[2][static_cast<std::size_t>(t.e[2])]);
    const Interval v = times({t.c, t.c}, x);
    slo += v.lo;
    shi += v.hi;
    size += t.m * std::max(std::fabs(x.lo), std::fabs(x.hi));
  }
  // The sum's roundings (one a term) and the coefficients' error (8 d u m each).
  const double e = (static_cast<double>(p.size()) + 8.0 * degree + 2.0) * kUnit * size;
  return {slo - e, shi + e};
}

void gradientAtPoint(const Problem& P, const glm::dvec3& m, Interval G[3]) {
  if (!P.tape) {
    for (int i = 0; i < 3; ++i) G[i] = evaluate(P.g[i], m, m, P.degree - 1);
    return;
  }
  const double point[3] = {m.x, m.y, m.z};
  DoubleDouble g[3];
  double error[3];
  P.tape->gradientWithBound(point, g, error);
  for (int i = 0; i < 3; ++i) {
    const double c = g[i].hi + g[i].lo; // hi + lo rounded: off by at most u |c| and |lo|'s part
    const double r = error[i] + std::fabs((g[i].hi - c) + g[i].lo) + 2.0 * kUnit * std::fabs(c);
    G[i] = widened({c - r, c + r});
  }
}

// Krawczyk's test of G = ∇f on the box X = [lo, hi] with H(X) given: 1 a unique zero, -1 none,
// 0 undecided.
int krawczyk(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, const Interval H[3][3], bool precise) {
  const glm::dvec3 m = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
  glm::dmat3 c; // glm: c[column][row]
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[j][i] = H[i][j].mid();
  if (!(std::fabs(glm::determinant(c)) > 0.0)) return 0;
  const glm::dmat3 y = glm::inverse(c);
  Interval G[3];
  if (precise) gradientAtPoint(P, m, G); // from the tape where there is one
  else
    for (int i = 0; i < 3; ++i) G[i] = evaluate(P.g[i], m, m, P.degree - 1);
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    double center = m[i], radius = 0.0, size = std::fabs(m[i]);
    for (int j = 0; j < 3; ++j) {
      const double yij = y[j][i];
      center -= yij * G[j].mid();
      radius += std::fabs(yij) * G[j].rad();
      size += std::fabs(yij * G[j].mid());
      double mc = (i == j ? 1.0 : 0.0), mr = 0.0; // (I - Y H(X))_ij
      for (int k = 0; k < 3; ++k) {
        mc -= y[k][i] * H[k][j].mid();
        mr += std::fabs(y[k][i]) * H[k][j].rad();
      }
      radius += (std::fabs(mc) + mr + 16.0 * kUnit) * r[j];
    }
    radius += 16.0 * kUnit * size;
    if (center + radius < lo[i] || center - radius > hi[i]) return -1;
    inside = inside && center - radius > lo[i] && center + radius < hi[i];
  }
  return inside ? 1 : 0;
}

// H(X) from the gradient's Bernstein coefficients on a box of width w: ∂g_a/∂x_c lies within
// d/w times the coefficients' differences along c, each off by at most twice their error.
void hessianOfBox(const Problem& P, const Tensor g[3], double w, Interval H[3][3]) {
  const Layout& L = P.L;
  const int n = L.n, d = n - 1;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      const std::size_t s = L.stride(c);
      const double* b = g[a].b.data();
      for (int i = 0; i < n - (c == 0); ++i)
        for (int j = 0; j < n - (c == 1); ++j)
          for (int k = 0; k < n - (c == 2); ++k) {
            const std::size_t at = L.at(i, j, k);
            const double diff = b[at + s] - b[at];
            lo = std::min(lo, diff);
            hi = std::max(hi, diff);
          }
      const double scale = d / w;
      H[a][c] = widened({scale * (lo - 2.0 * g[a].error), scale * (hi + 2.0 * g[a].error)});
    }
}

void hessianOfPoint(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, Interval H[3][3]) {
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) H[a][c] = evaluate(P.h[a][c], lo, hi, std::max(0, P.degree - 2));
}

// p at a point in plain double, from the point's powers (for Newton's method and the
// signature, which need no bound).
double valueAt(const Poly& p, const Powers& powers) {
  double v = 0.0;
  for (const Term& t : p)
    v += t.c * powers[0][static_cast<std::size_t>(t.e[0])] * powers[1][static_cast<std::size_t>(t.e[1])] *
         powers[2][static_cast<std::size_t>(t.e[2])];
  return v;
}

Powers powersOf(const glm::dvec3& p, int degree) {
  Powers powers{};
  for (int a = 0; a < 3; ++a) {
    powers[static_cast<std::size_t>(a)][0] = 1.0;
    for (int k = 1; k <= degree; ++k)
      powers[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] = powers[static_cast<std::size_t>(a)][static_cast<std::size_t>(k) - 1] * p[a];
  }
  return powers;
}

// The gradient and the Hessian at p (glm: h[column][row]).
void gradientAndHessian(const Problem& P, const glm::dvec3& p, glm::dvec3& g, glm::dmat3& h) {
  const auto powers = powersOf(p, P.degree);
  for (int i = 0; i < 3; ++i) {
    g[i] = valueAt(P.g[i], powers);
    for (int j = 0; j < 3; ++j) h[j][i] = valueAt(P.h[i][j], powers);
  }
}

glm::dvec3 gradientAt(const Problem& P, const glm::dvec3& p) {
  const auto powers = powersOf(p, P.degree);
  return {valueAt(P.g[0], powers), valueAt(P.g[1], powers), valueAt(P.g[2], powers)};
}

// Newton's method for ∇f = 0 from p, in double; nothing where it leaves `reach` of p or does
// not converge.
std::optional<glm::dvec3> newton(const Problem& P, glm::dvec3 p, double reach) {
  const glm::dvec3 start = p;
  for (int step = 0; step < 16; ++step) {
    glm::dmat3 h;
    glm::dvec3 g;
    gradientAndHessian(P, p, g, h);
    if (!(std::fabs(glm::determinant(h)) > 0.0)) return std::nullopt;
    const glm::dvec3 delta = glm::inverse(h) * g;
    p -= delta;
    if (!(glm::length(p - start) <= reach)) return std::nullopt;
    if (!(glm::length(delta) > 1e-15 * (1.0 + glm::length(p)))) return p;
  }
  return p;
}

// A symmetric 3x3 matrix's eigenvalues and eigenvectors (Jacobi's rotations; vectors[k] is
// the k-th eigenvalue's).
void symmetricEigen(double a[3][3], glm::dvec3& values, glm::dmat3& vectors) {
  vectors = glm::dmat3(1.0);
  for (int sweep = 0; sweep < 50; ++sweep)
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        if (std::fabs(a[i][j]) < 1e-300) continue;
        const double theta = 0.5 * std::atan2(2.0 * a[i][j], a[j][j] - a[i][i]);
        const double cs = std::cos(theta), sn = std::sin(theta);
        for (int k = 0; k < 3; ++k) { // columns i, j
          const double x = a[k][i], y = a[k][j];
          a[k][i] = cs * x - sn * y;
          a[k][j] = sn * x + cs * y;
        }
        for (int k = 0; k < 3; ++k) { // rows i, j
          const double x = a[i][k], y = a[j][k];
          a[i][k] = cs * x - sn * y;
          a[j][k] = sn * x + cs * y;
        }
        for (int k = 0; k < 3; ++k) {
          const double x = vectors[i][k], y = vectors[j][k];
          vectors[i][k] = cs * x - sn * y;
          vectors[j][k] = sn * x + cs * y;
        }
      }
  values = {a[0][0], a[1][1], a[2][2]};
}

void hessianEigen(const Problem& P, const glm::dvec3& p, glm::dvec3& values, glm::dmat3& vectors) {
  glm::dvec3 g;
  glm::dmat3 h;
  gradientAndHessian(P, p, g, h);
  double a[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = 0.5 * (h[i][j] + h[j][i]);
  symmetricEigen(a, values, vectors);
}

glm::dvec3 eigenvaluesAt(const Problem& P, const glm::dvec3& p) {
  glm::dvec3 values;
  glm::dmat3 vectors;
  hessianEigen(P, p, values, vectors);
  return values;
}

int positiveEigenvalues(const Problem& P, const glm::dvec3& p) {
  const glm::dvec3 e = eigenvaluesAt(P, p);
  return (e.x > 0) + (e.y > 0) + (e.z > 0);
}

// Levenberg-Marquardt on |∇f|^2 from p, kept in [lo, hi]: the critical point of an undecided
// set, where Newton's step fails (a cusp's Hessian is singular; the step converges there only
// linearly, so many steps).
glm::dvec3 leastGradient(const Problem& P, glm::dvec3 p, const glm::dvec3& lo, const glm::dvec3& hi) {
  glm::dvec3 g;
  glm::dmat3 h;
  gradientAndHessian(P, p, g, h);
  double mu = 1e-3 * glm::length(h[0]) * glm::length(h[0]) + 1e-300;
  for (int step = 0; step < 400; ++step) {
    const glm::dmat3 ht = glm::transpose(h);
    const glm::dmat3 a = ht * h + glm::dmat3(mu);
    if (!(std::fabs(glm::determinant(a)) > 0.0)) break;
    const glm::dvec3 q = glm::clamp(p - glm::inverse(a) * (ht * g), lo, hi);
    glm::dvec3 gq;
    glm::dmat3 hq;
    gradientAndHessian(P, q, gq, hq);
    if (glm::length(gq) < glm::length(g)) {
      const bool still = glm::length(q - p) <= 1e-16 * (1.0 + glm::length(p));
      p = q;
      g = gq;
      h = hq;
      mu *= 0.3;
      if (still) break;
    } else {
      mu *= 4.0;
      if (!(mu < 1e300)) break;
    }
  }
  return p;
}

// How many of the Hessian's eigenvalues at an undecided set's point are not 0: those over
// 1e-4 of the largest. At a cusp found to a relative distance δ by leastGradient the kernel's
// eigenvalue is about δ times the third derivatives; measured on the 15- and 30-cusp
// surfaces and the nonic's 27 D4 points: the zero ones are below 5e-6 of the largest (most
// below 1e-7) and the others above 0.1.
int rankAt(const Problem& P, const glm::dvec3& p) {
  const glm::dvec3 e = glm::abs(eigenvaluesAt(P, p));
  const double largest = std::max({e.x, e.y, e.z});
  if (!(largest > 0.0)) return 0;
  return (e.x > 1e-4 * largest) + (e.y > 1e-4 * largest) + (e.z > 1e-4 * largest);
}


// A cusp or worse to double's precision. Where ∇f vanishes to second order along the
// Hessian's kernel, |∇f| locates the point only to about the square root of its rounding
// (measured: 1e-6 on the 15-cusp quintic and at the nonic's D4 points). But the kernel's
// block of the Hessian vanishes there to first order. So Gauss-Newton on the residuals
// (e . ∇f for the `rank` eigenvectors e of the largest eigenvalues, v_a^T H v_b for the kernel's
// v_a, v_b), the vectors fixed at the start: their Jacobian has the rows e^T H and
// sum_ij v_a,i v_b,j ∇h_ij, of full rank 3 for A2 (λ1 λ2 f_vvv is not 0) and for D4 (its cubic
// form on the kernel is not degenerate). Nothing where it does not converge inside [lo, hi].
std::optional<glm::dvec3> degenerateNewton(const Problem& P, glm::dvec3 p, int rank, const glm::dvec3& lo,
                                           const glm::dvec3& hi) {
  Poly third[3][3][3]; // ∂h_ij / ∂x_c
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 3; ++c) third[i][j][c] = derivative(P.h[i][j], c);
  glm::dvec3 values;
  glm::dmat3 vectors;
  hessianEigen(P, p, values, vectors);
  std::array<int, 3> order{0, 1, 2}; // by |eigenvalue|, largest first
  std::sort(order.begin(), order.end(), [&](int i, int j) { return std::fabs(values[i]) > std::fabs(values[j]); });
  std::vector<glm::dvec3> range, kernel;
  for (int k = 0; k < 3; ++k) (k < rank ? range : kernel).push_back(vectors[order[static_cast<std::size_t>(k)]]);
  for (int step = 0; step < 30; ++step) {
    glm::dvec3 g;
    glm::dmat3 h; // h[column][row]
    gradientAndHessian(P, p, g, h);
    const auto powers = powersOf(p, P.degree);
    double dh[3][3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int c = 0; c < 3; ++c) dh[i][j][c] = valueAt(third[i][j][c], powers);
    std::vector<double> F;
    std::vector<glm::dvec3> J;
    for (const glm::dvec3& e : range) {
      F.push_back(glm::dot(e, g));
      J.push_back(glm::transpose(h) * e);
    }
    for (std::size_t a = 0; a < kernel.size(); ++a)
      for (std::size_t b = a; b < kernel.size(); ++b) {
        F.push_back(glm::dot(kernel[a], h * kernel[b]));
        glm::dvec3 row(0.0);
        for (int c = 0; c < 3; ++c)
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) row[c] += kernel[a][i] * kernel[b][j] * dh[i][j][c];
        J.push_back(row);
      }
    glm::dmat3 jtj(0.0);
    glm::dvec3 jtf(0.0);
    for (std::size_t r = 0; r < F.size(); ++r) {
      jtj += glm::outerProduct(J[r], J[r]);
      jtf += J[r] * F[r];
    }
    if (!(std::fabs(glm::determinant(jtj)) > 0.0)) return std::nullopt;
    const glm::dvec3 delta = glm::inverse(jtj) * jtf;
    p -= delta;
    if (!glm::all(glm::greaterThanEqual(p, lo)) || !glm::all(glm::lessThanEqual(p, hi))) return std::nullopt;
    if (!(glm::length(delta) > 1e-15 * (1.0 + glm::length(p)))) return p;
  }
  return p;
}

} // namespace sc::singular
