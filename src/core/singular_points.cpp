#include "core/singular_points.h"

#include "core/singular_numerics.h"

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

// A proven critical point in [lo, hi]: refined, proven again in a box 0.45e-12 of the search box
// on each side (under 1e-12 of the clip radius: the search cube is 2.05 radii wide) where it
// can be, its |f| bounded and its kind. None where f certainly is not 0 on that box:
// the box's one critical point is off the surface, so it holds no singular point.
std::optional<SingularPoint> proven(const Problem& P, const glm::dvec3& lo, const glm::dvec3& hi, double rootWidth) {
  SingularPoint s;
  s.position = newton(P, 0.5 * (lo + hi)).value_or(0.5 * (lo + hi));
  s.boxLow = lo;
  s.boxHigh = hi;
  if (glm::all(glm::greaterThan(s.position, lo)) && glm::all(glm::lessThan(s.position, hi))) {
    for (double delta : {0.45e-12 * rootWidth, 0.45e-10 * rootWidth, 0.45e-8 * rootWidth}) {
      const glm::dvec3 a = s.position - glm::dvec3(delta), b = s.position + glm::dvec3(delta);
      Interval H[3][3];
      hessianOfPoint(P, a, b, H);
      if (krawczyk(P, a, b, H, true) == 1) {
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
      UndecidedSet set;
      set.low = leaves[i].o;
      set.high = leaves[i].o + glm::dvec3(leaves[i].w);
      sets.push_back(set);
    }
    UndecidedSet& s = sets[static_cast<std::size_t>(setOf[static_cast<std::size_t>(r)])];
    s.low = glm::min(s.low, leaves[i].o);
    s.high = glm::max(s.high, leaves[i].o + glm::dvec3(leaves[i].w));
    ++s.boxes;
    s.centres.push_back(leaves[i].o + glm::dvec3(0.5 * leaves[i].w));
  }
  for (UndecidedSet& s : sets) {
    const glm::dvec3 extent = s.high - s.low;
    s.curve = std::max({extent.x, extent.y, extent.z}) > 16.0 * leaves.front().w;
    if (!s.curve) s.centres.clear();
  }
  return sets;
}

} // namespace

SingularSearch findSingularPoints(const expr::Expansion& expansion, int degree, const glm::dvec3& low,
                                  const glm::dvec3& high, const SingularOptions& options) {
  if (degree < 2 || degree > 40) throw std::invalid_argument("singular points: the degree must be 2 to 40");
  Problem P{degree, Layout{degree + 1}, polyOf(expansion), {}, {}, options.tape};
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
