// The certified first root: the Mørken–Reimers root finder (core/root_finder.h) in a low
// precision, where every decision is checked against a rounding-error bound, so the result is
// either certain or marked as not (then a higher precision redoes the ray).
// CPU twin of shaders/lib/certified_root.glsl (float, and double where the GL's fp64 is fast):
// the same subdivision and bound updates, but not yet the same in every case: the shader
// certifies a pinned root from r's signs at w ± δ where this returns Uncertain, and bounds an
// evaluation by Volk–Schumaker's 6du where this takes de Casteljau's 4du. Used by the CPU
// renderer in double (with a double-double redo) and by the tests as the oracle of the
// shaders' decisions.
//
// The bound (shaders/README.md, "Certified float", has the derivation; core/certified_bound.h the
// code), in one of two kinds:
//   UniformBound (the CPU renderer): |ĉ_k − c_k| <= E for every coefficient the finder holds,
//     the ray's start value E_0 = (2d + 12) u Σ_j N_qj max_k Σ_i M_pi |g_ijk| (+ the CPU stage's
//     error of G) covering the contraction c_k = Σ_ij M_pi N_qj g_ijk in working precision
//     (weights >= 0, Σ = 1, two sums of d+1 terms, inputs rounded once each: γ_{2d+5},
//     rounded up); each de Casteljau split (convex, d levels of s c_i + t c_{i+1}) maps E to
//     E (1 + 2 d u) + 4 d u max|c|.
//   LocalBound (the shaders' float path): |ĉ_k − c_k| <= E_k, from E_k = (d + 4) u
//     Σ_j N^b_qj |T_pbjk| + ((15d + 3) 2^-53 + ρ) S where the CPU computes T in double, by
//     column and band of rows, restricted to the band and its window in w (root.frag;
//     core/column_bands.h), else (2d + 12) u Σ_ij M_pi N_qj |g_ijk|; each split maps E to
//     split((1 + 2du) E + 4du |c|).
// Decisions and what makes them certain (E: E_k for LocalBound):
//   sign of c_k: |c_k| > E;
//   "no root in [lo, hi]": every c_k > E, or every c_k < −E (convex hull of the exact c);
//   a root in [lo, hi]: c_0 and c_d certain and of opposite signs (r(lo) = c_0, r(hi) = c_d);
//   that it is the first: every part before lo was excluded with certainty;
//   its position within δ: the bracket is narrower than 2δ, or the root is the only one in it
//   (UniformBound: all c_k certain, one sign change; LocalBound: at most one sign change for
//   any exact c within the bounds, mostSignChanges) and r(w ± δ) have certain, opposite signs.
// Anything else (a coefficient within E of 0 where it matters, a touching ray with no sign
// change, steps exhausted) is uncertain.
#pragma once

#include "core/bernstein.h"
#include "core/certified_bound.h"
#include "core/root_finder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace sc {

enum class Certainty { Certain, Uncertain };

struct CertifiedRoot {
  bool found = false; // the finder's answer (its best guess where uncertain)
  double w = -1.0;    // the root in w where found
  Certainty certainty = Certainty::Certain;
  int steps = 0;
  // Where the search for the next root may start (all crossings, core/ray_layers.h): the end of
  // the bracket or isolating interval that holds this root, so that [w, next] holds no other
  // root farther than the tolerance from w. Meaningful where found.
  double next = -1.0;
  // An uncertain answer from a bracket narrower than the tolerance without a certain sign
  // change: the ray touches zero there (a root of even multiplicity) or passes within the
  // bound of it.
  bool touching = false;
  bool certain() const { return certainty == Certainty::Certain; }
};

struct CertifiedOptions {
  double tolerance = 1e-6;     // bracket width in w at which the subdivision stops
  double positionWidth = 1e-4; // δ: a certain root is within δ of the true first root (in w)
  int maxSteps = 64;
  // The width an isolated root (the only one of its interval, for certain) is pinned to; below 0,
  // δ. A root pinned without isolation keeps δ: that no other sheet lies nearer. (GLSL twin:
  // certifiedFirstRootWidths' isolatedDelta, in a deep band's windows.)
  double isolatedPositionWidth = -1.0;
};

namespace certified {

// The control polygon's first zero in [0,1] with signs certain beyond `bound`; -1 when all
// coefficients have c_0's certain sign; 0 when c_0's sign is uncertain.
template <class Real, class Bound>
[[gnu::always_inline]] inline double firstPolygonZero(const Real* c, int d, const Bound& bound) {
  using P = WorkingPrecision<Real>;
  const int s0 = sign(P::value(c[0]), bound.at(0));
  if (s0 == 0) return 0.0;
  for (int k = 0; k < d; ++k) {
    const int s1 = sign(P::value(c[k + 1]), bound.at(k + 1));
    if (s1 == 0) return static_cast<double>(k + 1) / d;
    if (s1 != s0) {
      const double here = P::value(c[k]), next = P::value(c[k + 1]);
      return P::param((k + here / (here - next)) / d);
    }
  }
  return -1.0;
}

// One sign change, counted over certain signs only; `allCertain` says whether every sign was.
template <class Real, class Bound>
[[gnu::always_inline]] inline int signChanges(const Real* c, int d, const Bound& bound, bool& allCertain) {
  using P = WorkingPrecision<Real>;
  int changes = 0, last = sign(P::value(c[0]), bound.at(0));
  allCertain = last != 0;
  for (int k = 1; k <= d; ++k) {
    const int s = sign(P::value(c[k]), bound.at(k));
    if (s == 0) {
      allCertain = false;
      continue;
    }
    if (last != 0 && s != last) ++changes;
    last = s;
  }
  return changes;
}

// The most sign changes that any exact coefficients within the bounds can have: each uncertain
// coefficient may be positive, negative or zero (a two-state walk over the last nonzero sign).
// By Descartes' rule for Bernstein coefficients (variation diminishing) the roots in (0, 1) are
// at most this many, so a bracket whose count is 1 holds exactly one root, even where a
// coefficient next to the sign change is within its bound of zero, which is where the polygon
// crosses zero near a root: LocalBound's float path left most of its rays uncertain there.
// The finders test the pattern this amounts to (isolatedBySigns, below); this walk is its
// reference (tests/certified_root_test.cpp checks the two on every pattern).
template <class Real, class Bound>
[[gnu::always_inline]] inline int mostSignChanges(const Real* c, int d, const Bound& bound) {
  using P = WorkingPrecision<Real>;
  constexpr int kNone = -4 * (kMaxBernsteinDegree + 1); // unreachable state
  int plus = kNone, minus = kNone, none = 0; // most changes so far, by the last nonzero sign
  for (int k = 0; k <= d; ++k) {
    const int s = sign(P::value(c[k]), bound.at(k));
    const int toPlus = std::max({plus, minus + 1, none}), toMinus = std::max({minus, plus + 1, none});
    plus = s >= 0 ? toPlus : kNone;   // s == 0: this one may be positive, or zero (plus stays)
    minus = s <= 0 ? toMinus : kNone; // likewise
    if (s != 0) none = kNone;
  }
  return std::max({plus, minus, none});
}

// Whether c, a bracket, isolates one root for any exact coefficients within the bounds: c_0 and
// c_d of certain, opposite signs and mostSignChanges 1, in the pattern that amounts to (what the
// finders test: fewer operations a step than the two-state walk; the test checks the two agree
// on every pattern). With t_k = s_k s_0 (s_k the certain sign, 0 where uncertain): t runs
// 1 .. 1, at most one 0, then −1 .. −1 (non-increasing, t_d = −1). Any other pattern lets
// exact coefficients change sign three times: two uncertain ones between the runs (+ ? ? −
// can be + − + −), one inside a run (+ ? + −), or a run that comes back (+ − + −).
template <class Real, class Bound>
[[gnu::always_inline]] inline bool isolatedBySigns(const Real* c, int d, const Bound& bound) {
  using P = WorkingPrecision<Real>;
  const int s0 = sign(P::value(c[0]), bound.at(0));
  bool isolated = s0 != 0 && sign(P::value(c[d]), bound.at(d)) == -s0;
  int zeros = 0, last = 1;
  for (int k = 1; k <= d; ++k) {
    const int t = sign(P::value(c[k]), bound.at(k)) * s0;
    isolated = isolated && t <= last;
    zeros += t == 0 ? 1 : 0;
    last = t;
  }
  return isolated && zeros <= 1;
}

// r(t) by de Casteljau (convex, so its rounding stays within d levels of the split's).
// N: the arrays' capacity, > d (the degree-specialised finders use d + 1).
template <class Real, int N = kMaxBernsteinDegree + 1>
[[gnu::always_inline]] inline double evaluate(const Real* c, int d, double t) {
  std::array<Real, N> b{}, left{};
  for (int k = 0; k <= d; ++k) b[static_cast<std::size_t>(k)] = c[k];
  split(b.data(), d, t, left.data());
  return WorkingPrecision<Real>::value(b[0]);
}

// Newton's method bracketed in [0, 1] (c_0, c_d of opposite signs), on the values in double.
template <class Real, int N = kMaxBernsteinDegree + 1>
[[gnu::always_inline]] inline double newtonBisection(const Real* c, int d, double t, double tol) {
  using P = WorkingPrecision<Real>;
  double lo = 0.0, hi = 1.0;
  const bool increasing = P::value(c[d]) > P::value(c[0]);
  std::array<Real, N> diff{};
  for (int k = 0; k < d; ++k) diff[static_cast<std::size_t>(k)] = c[k + 1] - c[k];
  const int limit = newtonStepLimit(tol); // core/root_finder.h
  // The iterates need no certificate (the caller checks the root's position with the bound),
  // so r and r' are evaluated in O(d) (Volk–Schumaker, as the GLSL twin does), not by splits.
  for (int it = 0; it < limit && hi - lo > tol; ++it) {
    const double f = P::value(evaluateBernstein(c, d, P::fromParam(t)));
    if (f == 0.0) return t;
    if ((f > 0.0) == increasing) hi = t;
    else lo = t;
    const double df = d * P::value(evaluateBernstein(diff.data(), d - 1, P::fromParam(t)));
    double next = df != 0.0 ? t - f / df : -1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    next = P::param(next);
    if (std::fabs(next - t) < tol) return next;
    t = next;
  }
  return P::param(0.5 * (lo + hi));
}

// The finder itself, on arrays of capacity N > d. Always inlined, so that the wrappers below
// with a constant d get loops of constant length over arrays that fit in registers (as the
// GLSL twin's MAX_DEGREE does): the CPU renderer's rays run several times faster so.
template <class Real, int N, class Bound>
[[gnu::always_inline]] inline CertifiedRoot firstRoot(const Real* coefficients, int d, double a, double b,
                                                      const Bound& bound, const CertifiedOptions& opt) {
  using P = WorkingPrecision<Real>;
  CertifiedRoot result;
  if (!(a < b)) return result;
  double lo = a, hi = b;
  const auto uncertain = [&](double w) {
    result.certainty = Certainty::Uncertain;
    result.found = w >= 0.0;
    result.w = w;
    result.next = w >= 0.0 ? w : hi; // no bracket to go past: the caller steps past w
    return result;
  };
  if (!bound.finite()) return uncertain(-1.0);
  std::array<Real, N> base{}, c{}, left{};
  for (int k = 0; k <= d; ++k) base[static_cast<std::size_t>(k)] = coefficients[k];
  // Convex hull on the whole ray: one certain sign, no root anywhere.
  if (firstPolygonZero(base.data(), d, bound) < 0.0) return result;
  // base: r on [a, b], and its bound.
  Bound baseBound = bound, unused;
  if (b < 1.0) {
    baseBound.split(base.data(), d, P::param(b), baseBound, unused);
    split(base.data(), d, P::param(b), left.data()); // left: r on [0, b]
    base = left;
  }
  if (a > 0.0) {
    baseBound.split(base.data(), d, P::param(a / b), unused, baseBound);
    split(base.data(), d, P::param(a / b), left.data()); // base: r on [a, b]
  }
  c = base;
  Bound e = baseBound, leftBound;
  double t = -1.0;
  bool isolated = false, allCertain = false;
  for (; result.steps < opt.maxSteps; ++result.steps) {
    t = firstPolygonZero(c.data(), d, e);
    const bool restart = t < 0.0;
    if (restart && hi >= b) return result; // every part of [a, b] excluded with certainty
    const double width = hi - lo;
    if (!restart) {
      if (t == 0.0) return uncertain(lo); // r(lo)'s sign is uncertain
      const bool bracket = sign(P::value(c[0]), e.at(0)) * sign(P::value(c[static_cast<std::size_t>(d)]), e.at(d)) < 0;
      if (width <= opt.tolerance) {
        if (!bracket) { // a touching ray: no certain sign change
          result.touching = true;
          return uncertain(lo + t * width);
        }
        result.found = true;
        result.w = lo + t * width;
        result.next = hi;
        return result;
      }
      if constexpr (Bound::kIsolatedBySigns) {
        allCertain = true; // the bracket's one root is alone in it: all that the pinning needs
        if (isolatedBySigns(c.data(), d, e)) { // bracket && mostSignChanges == 1
          isolated = true;
          break;
        }
      } else if (bracket && signChanges(c.data(), d, e, allCertain) == 1) {
        isolated = true;
        break;
      }
    }
    // One split per step: of base at hi (restart on [hi, b]) or of c at the polygon's zero.
    std::array<Real, N> source = restart ? base : c;
    const double at = restart ? P::param((hi - a) / (b - a)) : P::param(std::clamp(t, 1.0 / 64.0, 63.0 / 64.0));
    Bound rightBound;
    (restart ? baseBound : e).split(source.data(), d, at, leftBound, rightBound);
    split(source.data(), d, at, left.data()); // source: the right part
    const double mid = restart ? hi : lo + at * width;
    // The left part is skipped only when it holds no root for certain.
    const int s0 = sign(P::value(left[0]), leftBound.at(0));
    bool leftExcluded = !restart && s0 != 0;
    for (int k = 1; k <= d && leftExcluded; ++k)
      leftExcluded = sign(P::value(left[static_cast<std::size_t>(k)]), leftBound.at(k)) == s0;
    if (restart) {
      c = source;
      e = rightBound;
      lo = hi;
      hi = b;
    } else if (!leftExcluded) {
      c = left;
      e = leftBound;
      hi = mid;
    } else {
      c = source;
      e = rightBound;
      lo = mid;
    }
  }
  if (!isolated) {
    t = firstPolygonZero(c.data(), d, e);
    return uncertain(t >= 0.0 ? lo + t * (hi - lo) : -1.0); // out of steps
  }
  const double width = hi - lo;
  const double local = newtonBisection<Real, N>(c.data(), d, t, opt.tolerance / width);
  result.found = true;
  result.w = lo + local * width;
  result.next = hi; // the only root of [lo, hi]
  const double isolatedWidth = opt.isolatedPositionWidth >= 0.0 ? opt.isolatedPositionWidth : opt.positionWidth;
  if (width <= 2.0 * isolatedWidth) return result;
  if (!allCertain) return uncertain(result.w);
  // The only root of [lo, hi] lies between w - δ and w + δ if r has c_0's sign at the left and
  // c_d's at the right, for certain (evaluation by de Casteljau: the split's bound).
  const double delta = isolatedWidth / width;
  const int s0 = sign(P::value(c[0]), e.at(0));
  const double left0 = P::param(local - delta), right0 = P::param(local + delta);
  const bool leftOk =
      left0 <= 0.0 || sign(evaluate<Real, N>(c.data(), d, left0), e.evaluation(c.data(), d, left0)) == s0;
  const bool rightOk =
      right0 >= 1.0 || sign(evaluate<Real, N>(c.data(), d, right0), e.evaluation(c.data(), d, right0)) == -s0;
  if (!(leftOk && rightOk)) return uncertain(result.w);
  return result;
}

template <class Real, int D>
CertifiedRoot firstRootOfDegree(const Real* c, double a, double b, double bound, const CertifiedOptions& opt) {
  return firstRoot<Real, D + 1>(c, D, a, b, UniformBound<Real>{bound}, opt);
}

// Degrees with a specialised finder (the gallery's and a little beyond); above, one finder
// with a runtime degree.
inline constexpr int kSpecialisedDegrees = 16;

template <class Real, int... D>
CertifiedRoot dispatch(std::integer_sequence<int, D...>, const Real* c, int d, double a, double b, double bound,
                       const CertifiedOptions& opt) {
  using Finder = CertifiedRoot (*)(const Real*, double, double, double, const CertifiedOptions&);
  static constexpr Finder finders[] = {&firstRootOfDegree<Real, D + 1>...};
  return finders[d - 1](c, a, b, bound, opt);
}

template <class Real>
CertifiedRoot firstRootAnyDegree(const Real* c, int d, double a, double b, double bound, const CertifiedOptions& opt) {
  return firstRoot<Real, kMaxBernsteinDegree + 1>(c, d, a, b, UniformBound<Real>{bound}, opt);
}

} // namespace certified

// The first root of r(w) = Σ c_k B_k(w) in [a, b], with |ĉ_k − c_k| <= bound for the given c.
template <class Real>
CertifiedRoot certifiedFirstRoot(const Real* coefficients, int d, double a, double b, double bound,
                                 const CertifiedOptions& opt = {}) {
  if (d >= 1 && d <= certified::kSpecialisedDegrees)
    return certified::dispatch(std::make_integer_sequence<int, certified::kSpecialisedDegrees>{}, coefficients, d, a, b,
                               bound, opt);
  return certified::firstRootAnyDegree(coefficients, d, a, b, bound, opt);
}

// The same with a bound per coefficient, |ĉ_k − c_k| <= bounds[k] (LocalBound): the shaders'
// finder, for the tests (one finder for every degree: not on a hot path).
template <class Real>
CertifiedRoot certifiedFirstRoot(const Real* coefficients, int d, double a, double b, const double* bounds,
                                 const CertifiedOptions& opt = {}) {
  certified::LocalBound<Real, kMaxBernsteinDegree + 1> bound;
  for (int k = 0; k <= d; ++k) bound.e[static_cast<std::size_t>(k)] = bounds[k];
  return certified::firstRoot<Real, kMaxBernsteinDegree + 1>(coefficients, d, a, b, bound, opt);
}

} // namespace sc
