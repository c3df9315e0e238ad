#include "core/singular_points.h"

#include "core/singular_tensor.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

namespace sc {

const char* singularKindName(SingularKind kind) {
  switch (kind) {
  case SingularKind::Node: return "node";
  case SingularKind::Isolated: return "isolated";
  case SingularKind::Cusp: return "cusp";
  case SingularKind::Degenerate: return "degenerate";
  }
  return "node";
}

namespace {

using namespace singular;

struct Interval {
  double lo, hi;
  double mid() const { return 0.5 * (lo + hi); }
  double rad() const { return 0.5 * (hi - lo); }
};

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

struct Problem {
  int degree;
  Layout L;
  Poly f, g[3], h[3][3];
};

// Krawczyk's test of G = ∇f on the box X = [lo, hi] with H(X) given: 1 a unique zero, -1 none,
// 0 undecided.
int krawczyk(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, const Interval H[3][3]) {
  const glm::dvec3 m = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
  glm::dmat3 c; // glm: c[column][row]
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[j][i] = H[i][j].mid();
  if (!(std::fabs(glm::determinant(c)) > 0.0)) return 0;
  const glm::dmat3 y = glm::inverse(c);
  Interval G[3];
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
double valueAt(const Poly& p, const std::array<std::array<double, 41>, 3>& powers) {
  double v = 0.0;
  for (const Term& t : p)
    v += t.c * powers[0][static_cast<std::size_t>(t.e[0])] * powers[1][static_cast<std::size_t>(t.e[1])] *
         powers[2][static_cast<std::size_t>(t.e[2])];
  return v;
}

std::array<std::array<double, 41>, 3> powersOf(const glm::dvec3& p, int degree) {
  std::array<std::array<double, 41>, 3> powers{};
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
std::optional<glm::dvec3> newton(const Problem& P, glm::dvec3 p, double reach = HUGE_VAL) {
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

}  // namespace

namespace {

struct Box {
  glm::dvec3 o; // the low corner
  double w;
  int depth;
  std::array<Tensor, 4> t; // f, f_x, f_y, f_z
};

// The children of b, each axis halved (de Casteljau, no copies of the parent's tensors), less
// those where f certainly keeps one sign: f is split first, and the gradient's tensors only
// along the halvings that lead to a child kept (most of the surface's neighbourhood is dropped
// by f alone). `dropped` counts the children left out.
std::vector<Box> children(const Box& b, const Layout& L, long long& dropped) {
  std::array<Box, 8> all;
  for (int c = 0; c < 8; ++c) {
    all[static_cast<std::size_t>(c)].w = 0.5 * b.w;
    all[static_cast<std::size_t>(c)].depth = b.depth + 1;
    all[static_cast<std::size_t>(c)].o = b.o + 0.5 * b.w * glm::dvec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  }
  std::array<bool, 8> kept{};
  std::array<Tensor, 2> x, y;
  for (int k = 0; k < 4; ++k) {
    const auto wanted = [&](int c, int mask) { // a kept child among those c reaches under mask
      for (int d = 0; d < 8; ++d)
        if ((d & mask) == c && (k == 0 || kept[static_cast<std::size_t>(d)])) return true;
      return false;
    };
    if (!wanted(0, 0)) break;
    splitAxis(b.t[static_cast<std::size_t>(k)], L, 0, x[0], x[1]);
    for (int i = 0; i < 2; ++i) {
      if (!wanted(i, 1)) continue;
      splitAxis(x[static_cast<std::size_t>(i)], L, 1, y[0], y[1]);
      for (int j = 0; j < 2; ++j) {
        const int c = i | (j << 1);
        if (!wanted(c, 3)) continue;
        splitAxis(y[static_cast<std::size_t>(j)], L, 2, all[static_cast<std::size_t>(c)].t[static_cast<std::size_t>(k)],
                  all[static_cast<std::size_t>(c | 4)].t[static_cast<std::size_t>(k)]);
      }
    }
    if (k == 0)
      for (int c = 0; c < 8; ++c) kept[static_cast<std::size_t>(c)] = !certainlyNonZero(all[static_cast<std::size_t>(c)].t[0]);
  }
  std::vector<Box> out;
  for (int c = 0; c < 8; ++c)
    if (kept[static_cast<std::size_t>(c)]) out.push_back(std::move(all[static_cast<std::size_t>(c)]));
  dropped += 8 - static_cast<long long>(out.size());
  return out;
}

// A proven critical point in [lo, hi]: refined, proven again in a box 1e-12 of the search box
// where it can be, its |f| bounded and its kind. None where f certainly is not 0 on that box:
// the box's one critical point is off the surface, so it holds no singular point.
std::optional<SingularPoint> proven(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, double rootWidth) {
  SingularPoint s;
  s.position = newton(P, 0.5 * (lo + hi)).value_or(0.5 * (lo + hi));
  s.boxLow = lo;
  s.boxHigh = hi;
  if (glm::all(glm::greaterThan(s.position, lo)) && glm::all(glm::lessThan(s.position, hi))) {
    for (double delta : {1e-12 * rootWidth, 1e-10 * rootWidth, 1e-8 * rootWidth}) {
      const glm::dvec3 a = s.position - glm::dvec3(delta), b = s.position + glm::dvec3(delta);
      Interval H[3][3];
      hessianOfPoint(P, a, b, H);
      if (krawczyk(P, a, b, H) == 1) {
        s.boxLow = a;
        s.boxHigh = b;
        break;
      }
    }
  } else {
    s.position = 0.5 * (lo + hi);
  }
  const Interval f = evaluate(P.f, s.boxLow, s.boxHigh, P.degree);
  s.fBound = std::max(std::fabs(f.lo), std::fabs(f.hi));
  if (f.lo > 0.0 || f.hi < 0.0) {
    // Off the surface. Where f there is within 1e-6 of its terms' size, a singular point of a
    // surface close by (a constant rounded in the formula): kept apart as near-singular.
    double size = 0.0;
    for (const Term& t : P.f)
      size += std::fabs(t.c) * std::pow(std::fabs(s.position.x), t.e[0]) * std::pow(std::fabs(s.position.y), t.e[1]) *
              std::pow(std::fabs(s.position.z), t.e[2]);
    if (std::min(std::fabs(f.lo), std::fabs(f.hi)) > 1e-6 * size) return std::nullopt;
    s.onSurface = false;
  }
  const int positive = positiveEigenvalues(P, s.position);
  s.kind = positive == 0 || positive == 3 ? SingularKind::Isolated : SingularKind::Node;
  return s;
}

// The tensors' error bound is inherited: each halving adds to the root box's, whose terms are
// as large as f is at the box's far corners (|x|^d there). Deep in the box it can exceed the
// coefficients themselves, and then no sign is certain. Where a tensor's error is over 1e-6
// of its largest coefficient, all four are converted again from the monomials over this box,
// with an error from the terms' sizes here.
void rebase(const Problem& P, Box& b) {
  const bool stale = std::any_of(b.t.begin(), b.t.end(), [](const Tensor& t) {
    double m = 0.0;
    for (double v : t.b) m = std::max(m, std::fabs(v));
    return t.error > 1e-6 * m;
  });
  if (!stale) return;
  b.t[0] = bernstein(P.f, P.L, b.o, b.w);
  for (int a = 0; a < 3; ++a) b.t[static_cast<std::size_t>(a) + 1] = bernstein(P.g[a], P.L, b.o, b.w);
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

void classify(const Problem& P, UndecidedSet& u) {
  u.point = leastGradient(P, 0.5 * (u.low + u.high), u.low, u.high);
  const Interval f = evaluate(P.f, u.low, u.high, P.degree);
  u.fBound = std::max(std::fabs(f.lo), std::fabs(f.hi));
  const int rank = rankAt(P, u.point);
  if (rank >= 3) {
    const int positive = positiveEigenvalues(P, u.point);
    u.kind = positive == 0 || positive == 3 ? SingularKind::Isolated : SingularKind::Node;
  } else {
    u.kind = rank == 2 ? SingularKind::Cusp : SingularKind::Degenerate;
    if (const std::optional<glm::dvec3> q = degenerateNewton(P, u.point, rank, u.low, u.high)) u.point = *q;
  }
}

struct Cube {
  glm::dvec3 lo, hi;
  bool holds(const glm::dvec3& a, const glm::dvec3& b) const {
    return glm::all(glm::lessThanEqual(lo, a)) && glm::all(glm::lessThanEqual(b, hi));
  }
};

// A cube about p (Newton's point from a box's centre) where Krawczyk proves exactly one
// critical point of f, H(X) from the gradient's Bernstein coefficients over the cube: first the
// cube about p that holds all of the box b (then b is settled), then smaller ones. Centred on
// the point, Krawczyk's operator needs only ||I - Y H(X)|| < 1, which holds on far larger cubes
// than the subdivision's own boxes, where the point sits anywhere.
std::optional<Cube> provenCube(const Problem& P, const glm::dvec3& p, const Box& b) {
  const glm::dvec3 hi = b.o + glm::dvec3(b.w);
  double r = 0.0;
  for (int a = 0; a < 3; ++a) r = std::max({r, p[a] - b.o[a], hi[a] - p[a]});
  r *= 1.001;
  for (int attempt = 0; attempt < 3; ++attempt, r *= 0.125) {
    const glm::dvec3 lo = p - glm::dvec3(r);
    Tensor g[3];
    for (int a = 0; a < 3; ++a) g[a] = bernstein(P.g[a], P.L, lo, 2.0 * r);
    Interval H[3][3];
    hessianOfBox(P, g, 2.0 * r, H);
    if (krawczyk(P, lo, p + glm::dvec3(r), H) == 1) return Cube{lo, p + glm::dvec3(r)};
  }
  return std::nullopt;
}

struct Leaf {
  glm::dvec3 o;
  double w;
};

std::vector<UndecidedSet> grouped(const std::vector<Leaf>& leaves, const glm::dvec3& root) {
  std::vector<std::array<long long, 3>> cell;
  std::map<std::array<long long, 3>, int> at;
  for (const Leaf& b : leaves) {
    std::array<long long, 3> c{};
    for (int a = 0; a < 3; ++a) c[static_cast<std::size_t>(a)] = std::llround((b.o[a] - root[a]) / b.w);
    at.emplace(c, static_cast<int>(cell.size()));
    cell.push_back(c);
  }
  std::vector<int> parent(leaves.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const auto find = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  for (std::size_t i = 0; i < leaves.size(); ++i) // each leaf and its 26 neighbours
    for (int d = 0; d < 27; ++d) {
      std::array<long long, 3> c = cell[i];
      c[0] += d % 3 - 1;
      c[1] += d / 3 % 3 - 1;
      c[2] += d / 9 - 1;
      const auto j = at.find(c);
      if (j != at.end()) parent[static_cast<std::size_t>(find(static_cast<int>(i)))] = find(j->second);
    }
  std::vector<UndecidedSet> sets;
  std::vector<int> setOf(leaves.size(), -1);
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const int r = find(static_cast<int>(i));
    if (setOf[static_cast<std::size_t>(r)] < 0) {
      setOf[static_cast<std::size_t>(r)] = static_cast<int>(sets.size());
      sets.push_back({leaves[i].o, leaves[i].o + glm::dvec3(leaves[i].w), 0, false});
    }
    UndecidedSet& s = sets[static_cast<std::size_t>(setOf[static_cast<std::size_t>(r)])];
    s.low = glm::min(s.low, leaves[i].o);
    s.high = glm::max(s.high, leaves[i].o + glm::dvec3(leaves[i].w));
    ++s.boxes;
  }
  for (UndecidedSet& s : sets) {
    const glm::dvec3 extent = s.high - s.low;
    s.curve = std::max({extent.x, extent.y, extent.z}) > 16.0 * leaves.front().w;
  }
  return sets;
}

} // namespace

SingularSearch findSingularPoints(const expr::Expansion& expansion, int degree, const glm::dvec3& low,
                                  const glm::dvec3& high, const SingularOptions& options) {
  if (degree < 2 || degree > 40) throw std::invalid_argument("singular points: the degree must be 2 to 40");
  Problem P{degree, Layout{degree + 1}, polyOf(expansion), {}, {}};
  for (int a = 0; a < 3; ++a) {
    P.g[a] = derivative(P.f, a);
    for (int c = 0; c < 3; ++c) P.h[a][c] = derivative(P.g[a], c);
  }
  const double w = std::max({high.x - low.x, high.y - low.y, high.z - low.z});
  Box root{low, w, 0, {}};
  root.t[0] = bernstein(P.f, P.L, low, w);
  for (int a = 0; a < 3; ++a) root.t[static_cast<std::size_t>(a) + 1] = bernstein(P.g[a], P.L, low, w);
  SingularSearch out;
  std::vector<Box> stack{std::move(root)};
  std::vector<Leaf> leaves;
  std::vector<Cube> settled; // cubes proven to hold exactly one critical point, listed
  const auto settle = [&](const Cube& c) {
    settled.push_back(c);
    out.proven.push_back({c.lo, c.hi});
  };
  const auto addPoint = [&](const std::optional<SingularPoint>& s) {
    std::vector<SingularPoint>& list = s && !s->onSurface ? out.nearSingular : out.points;
    if (s && std::none_of(list.begin(), list.end(),
                          [&](const SingularPoint& q) { return glm::length(q.position - s->position) <= 1e-9 * w; }))
      list.push_back(*s);
  };
  while (!stack.empty()) {
    Box b = std::move(stack.back());
    stack.pop_back();
    if (++out.boxes > options.maxBoxes) throw std::invalid_argument("singular points: more boxes than the limit");
    if (options.progress &&
        !options.progress({options.boxesBefore + out.boxes, options.pointsBefore + out.points.size()}))
      throw SingularSearchStopped{std::move(out)};
    if (options.ballRadius > 0.0) { // the distance from the ball's centre to the box, bounded below
      const glm::dvec3 gap = glm::max(glm::max(b.o - options.ballCenter, options.ballCenter - b.o - glm::dvec3(b.w)), glm::dvec3(0.0));
      if (glm::length(gap) * (1.0 - 1e-12) > options.ballRadius) continue;
    }
    if (std::any_of(b.t.begin(), b.t.end(), certainlyNonZero)) continue;
    if (gradientCertainlyNonZero(&b.t[1], gradientAt(P, b.o + glm::dvec3(0.5 * b.w)))) continue;
    if (std::any_of(settled.begin(), settled.end(), [&](const Cube& c) { return c.holds(b.o, b.o + glm::dvec3(b.w)); }))
      continue; // its critical point, if it has one, is listed
    if (b.depth >= 2) {
      Interval H[3][3];
      hessianOfBox(P, &b.t[1], b.w, H);
      const int k = krawczyk(P, b.o, b.o + glm::dvec3(b.w), H);
      if (k < 0) continue;
      if (k > 0) {
        settle(Cube{b.o, b.o + glm::dvec3(b.w)});
        addPoint(proven(P, b.o, b.o + glm::dvec3(b.w), w));
        continue;
      }
    }
    if (b.depth >= 3) { // Newton's point from the box's centre, proven in a cube about it
      const std::optional<glm::dvec3> found = newton(P, b.o + glm::dvec3(0.5 * b.w), 2.0 * b.w);
      const glm::dvec3 p = found.value_or(glm::dvec3(0.0));
      if (found && std::none_of(settled.begin(), settled.end(), [&](const Cube& c) { return c.holds(p, p); })) {
        if (const std::optional<Cube> cube = provenCube(P, p, b)) {
          settle(*cube);
          addPoint(proven(P, cube->lo, cube->hi, w));
          if (cube->holds(b.o, b.o + glm::dvec3(b.w))) continue;
        }
      }
    }
    if (b.depth >= options.leastDepth) {
      leaves.push_back({b.o, b.w});
      continue;
    }
    rebase(P, b);
    for (Box& c : children(b, P.L, out.boxes)) stack.push_back(std::move(c));
  }
  if (!leaves.empty()) out.undecided = grouped(leaves, low);
  // A set of the least boxes that is not a curve is searched again as one box about it, a
  // quarter larger on every side, 8 halvings deep: a point on a face between two of the least
  // boxes is in neither's interior (so Krawczyk proves it in neither), and a point whose
  // Hessian varies much at the least width is proven in smaller boxes. What that search leaves
  // replaces the set.
  if (options.refineSets) {
    std::vector<UndecidedSet> left;
    for (const UndecidedSet& u : out.undecided) {
      if (u.curve) {
        left.push_back(u);
        continue;
      }
      const glm::dvec3 margin = glm::dvec3(0.25 * std::max({u.high.x - u.low.x, u.high.y - u.low.y, u.high.z - u.low.z}));
      SingularOptions again = options;
      again.leastDepth = 8;
      again.refineSets = false;
      again.boxesBefore = options.boxesBefore + out.boxes;
      again.pointsBefore = options.pointsBefore + out.points.size();
      SingularSearch inner;
      try {
        inner = findSingularPoints(expansion, degree, u.low - margin, u.high + margin, again);
      } catch (SingularSearchStopped& stopped) {
        out.boxes += stopped.found.boxes;
        out.points.insert(out.points.end(), stopped.found.points.begin(), stopped.found.points.end());
        throw SingularSearchStopped{std::move(out)};
      }
      out.boxes += inner.boxes;
      for (const std::vector<SingularPoint>* from : {&inner.points, &inner.nearSingular}) {
        std::vector<SingularPoint>& to = from == &inner.points ? out.points : out.nearSingular;
        for (const SingularPoint& q : *from)
          if (std::none_of(to.begin(), to.end(),
                           [&](const SingularPoint& o) { return glm::length(o.position - q.position) <= 1e-9 * w; }))
            to.push_back(q);
      }
      for (const UndecidedSet& v : inner.undecided) left.push_back(v);
      out.proven.insert(out.proven.end(), inner.proven.begin(), inner.proven.end());
    }
    out.undecided = std::move(left);
  }
  if (options.refineSets) { // once, in the outer search
    std::vector<UndecidedSet> left;
    for (UndecidedSet& u : out.undecided) {
      if (std::any_of(out.proven.begin(), out.proven.end(), [&](const std::array<glm::dvec3, 2>& c) {
            return Cube{c[0], c[1]}.holds(u.low, u.high);
          }))
        continue; // settled by a box proven later
      if (!u.curve) {
        classify(P, u);
        u.atProvenPoint = std::any_of(out.points.begin(), out.points.end(), [&](const SingularPoint& q) {
          return glm::length(q.position - u.point) <= 1e-9 * w;
        });
      }
      left.push_back(u);
    }
    out.undecided = std::move(left);
  }
  return out;
}

} // namespace sc
