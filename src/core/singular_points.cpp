#include "core/singular_points.h"

#include "core/singular_tensor.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace sc {

const char* singularKindName(SingularKind kind) { return kind == SingularKind::Node ? "node" : "isolated"; }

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
      for (std::size_t k = 0; k < g[a].b.size(); ++k) {
        if ((k / s) % static_cast<std::size_t>(n) == static_cast<std::size_t>(n - 1)) continue;
        const double diff = g[a].b[k + s] - g[a].b[k];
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

// Newton's method for ∇f = 0 from p, in double.
glm::dvec3 newton(const Problem& P, glm::dvec3 p) {
  for (int step = 0; step < 12; ++step) {
    glm::dmat3 h;
    glm::dvec3 g;
    for (int i = 0; i < 3; ++i) {
      g[i] = evaluate(P.g[i], p, p, P.degree - 1).mid();
      for (int j = 0; j < 3; ++j) h[j][i] = evaluate(P.h[i][j], p, p, std::max(0, P.degree - 2)).mid();
    }
    if (!(std::fabs(glm::determinant(h)) > 0.0)) break;
    const glm::dvec3 delta = glm::inverse(h) * g;
    p -= delta;
    if (!(glm::length(delta) > 1e-17 * (1.0 + glm::length(p)))) break;
  }
  return p;
}

// The signature of the Hessian at p: how many of its eigenvalues are positive (Jacobi's
// rotations of the symmetric 3x3 matrix).
int positiveEigenvalues(const Problem& P, const glm::dvec3& p) {
  double a[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      a[i][j] = 0.5 * (evaluate(P.h[i][j], p, p, std::max(0, P.degree - 2)).mid() +
                       evaluate(P.h[j][i], p, p, std::max(0, P.degree - 2)).mid());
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
      }
  return (a[0][0] > 0) + (a[1][1] > 0) + (a[2][2] > 0);
}

}  // namespace

namespace {

struct Box {
  glm::dvec3 o; // the low corner
  double w;
  int depth;
  std::array<Tensor, 4> t; // f, f_x, f_y, f_z
};

// The eight children of b, each axis halved (de Casteljau, no copies of the parent's tensors).
std::vector<Box> children(const Box& b, const Layout& L) {
  std::vector<Box> out(8);
  for (int c = 0; c < 8; ++c) {
    out[static_cast<std::size_t>(c)].w = 0.5 * b.w;
    out[static_cast<std::size_t>(c)].depth = b.depth + 1;
    out[static_cast<std::size_t>(c)].o = b.o + 0.5 * b.w * glm::dvec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  }
  std::array<Tensor, 2> x, y;
  for (int k = 0; k < 4; ++k) {
    splitAxis(b.t[static_cast<std::size_t>(k)], L, 0, x[0], x[1]);
    for (int i = 0; i < 2; ++i) {
      splitAxis(x[static_cast<std::size_t>(i)], L, 1, y[0], y[1]);
      for (int j = 0; j < 2; ++j) {
        const int c = i | (j << 1);
        splitAxis(y[static_cast<std::size_t>(j)], L, 2, out[static_cast<std::size_t>(c)].t[static_cast<std::size_t>(k)],
                  out[static_cast<std::size_t>(c | 4)].t[static_cast<std::size_t>(k)]);
      }
    }
  }
  return out;
}

// A proven critical point in [lo, hi]: refined, proven again in a box 1e-12 of the search box
// where it can be, its |f| bounded and its kind. None where f certainly is not 0 on that box:
// the box's one critical point is off the surface, so it holds no singular point.
std::optional<SingularPoint> proven(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, double rootWidth) {
  SingularPoint s;
  s.position = newton(P, 0.5 * (lo + hi));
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

std::vector<UndecidedSet> grouped(const std::vector<Box>& leaves, const glm::dvec3& root) {
  std::vector<std::array<long long, 3>> cell;
  for (const Box& b : leaves) {
    std::array<long long, 3> c{};
    for (int a = 0; a < 3; ++a) c[static_cast<std::size_t>(a)] = std::llround((b.o[a] - root[a]) / b.w);
    cell.push_back(c);
  }
  std::vector<int> parent(leaves.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const auto find = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  for (std::size_t i = 0; i < leaves.size(); ++i) // few leaves: pairs suffice
    for (std::size_t j = i + 1; j < leaves.size(); ++j) {
      bool touch = true;
      for (int a = 0; a < 3; ++a) touch = touch && std::llabs(cell[i][static_cast<std::size_t>(a)] - cell[j][static_cast<std::size_t>(a)]) <= 1;
      if (touch) parent[static_cast<std::size_t>(find(static_cast<int>(i)))] = find(static_cast<int>(j));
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
  std::vector<Box> stack{std::move(root)}, leaves;
  while (!stack.empty()) {
    Box b = std::move(stack.back());
    stack.pop_back();
    if (++out.boxes > options.maxBoxes) throw std::invalid_argument("singular points: more boxes than the limit");
    if (std::any_of(b.t.begin(), b.t.end(), certainlyNonZero)) continue;
    if (b.depth >= 2) {
      Interval H[3][3];
      hessianOfBox(P, &b.t[1], b.w, H);
      const int k = krawczyk(P, b.o, b.o + glm::dvec3(b.w), H);
      if (k < 0) continue;
      if (k > 0) {
        const std::optional<SingularPoint> s = proven(P, b.o, b.o + glm::dvec3(b.w), w);
        std::vector<SingularPoint>& list = s && !s->onSurface ? out.nearSingular : out.points;
        if (s && std::none_of(list.begin(), list.end(), [&](const SingularPoint& q) {
              return glm::length(q.position - s->position) <= 1e-9 * w;
            }))
          list.push_back(*s);
        continue;
      }
    }
    if (b.depth >= options.leastDepth) {
      leaves.push_back(std::move(b));
      continue;
    }
    for (Box& c : children(b, P.L)) stack.push_back(std::move(c));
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
      SingularSearch inner = findSingularPoints(expansion, degree, u.low - margin, u.high + margin, again);
      out.boxes += inner.boxes;
      for (const std::vector<SingularPoint>* from : {&inner.points, &inner.nearSingular}) {
        std::vector<SingularPoint>& to = from == &inner.points ? out.points : out.nearSingular;
        for (const SingularPoint& q : *from)
          if (std::none_of(to.begin(), to.end(),
                           [&](const SingularPoint& o) { return glm::length(o.position - q.position) <= 1e-9 * w; }))
            to.push_back(q);
      }
      for (const UndecidedSet& v : inner.undecided) left.push_back(v);
    }
    out.undecided = std::move(left);
  }
  return out;
}

} // namespace sc
