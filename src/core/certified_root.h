// The certified first root: the Mørken–Reimers root finder (core/root_finder.h) in a low
// precision, where every decision is checked against a rounding-error bound, so the result is
// either certain or marked as not (then a higher precision redoes the ray).
// CPU twin of shaders/lib/certified_root.glsl (float, and double where the GL's fp64 is fast):
// the same steps under the same names (restrictWithBound, subdivisionStep, pinCertain), the same
// bound updates and the same decisions; tests/certified_probe_test.cpp runs the two on the same
// rows and compares them decision by decision. What differs is arithmetic, not algorithm: here
// the bounds and the interval ends are doubles, there floats rounded up. Used by the CPU
// renderer in double (with a double-double redo; render/cpu/batch_root.cpp runs it lane by lane)
// and by the tests as the oracle of the shaders' decisions.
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
//   its position within δ: the bracket is narrower than the tolerance; or the root is the only
//   one in [lo, hi] (UniformBound: all c_k certain, one sign change; LocalBound: at most one
//   sign change for any exact c within the bounds, mostSignChanges) and [lo, hi] is narrower
//   than 2δ or c has c_0's certain sign at w − δ and c_d's at w + δ; or (pinned: r(lo)'s sign
//   uncertain, a bracket narrower than the tolerance without certain end signs, an isolated
//   root with an uncertain sign beside it) w − δ <= lo and base has certain, opposite signs at
//   w ∓ δ (evaluated by Volk–Schumaker, its rounding 6 d u Σ|c_k| B_k(w)).
// Anything else (a touching ray, a coefficient within E of 0 where the pin's signs are taken,
// steps exhausted) is uncertain.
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
  // How far the true root may be from w, where certain and found: the bracket's width, or the
  // width the root was pinned to by signs (δ, or isolatedPositionWidth for an isolated root).
  double within = 0.0;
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
[[gnu::always_inline]] inline double certainPolygonZero(const Real* c, int d, const Bound& bound) {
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

// The sign changes over certain signs only.
template <class Real, class Bound>
[[gnu::always_inline]] inline int certainSignChanges(const Real* c, int d, const Bound& bound) {
  using P = WorkingPrecision<Real>;
  int changes = 0, last = sign(P::value(c[0]), bound.at(0));
  for (int k = 1; k <= d; ++k) {
    const int s = sign(P::value(c[k]), bound.at(k));
    if (s == 0) continue;
    if (last != 0 && s != last) ++changes;
    last = s;
  }
  return changes;
}

template <class Real, class Bound>
[[gnu::always_inline]] inline bool allSignsCertain(const Real* c, int d, const Bound& bound) {
  for (int k = 0; k <= d; ++k)
    if (sign(WorkingPrecision<Real>::value(c[k]), bound.at(k)) == 0) return false;
  return true;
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

// Whether the bracket c (a bracket: c_0, c_d of certain, opposite signs) holds exactly one root:
// isolatedBySigns for a bound per coefficient; for one bound, one change over signs all
// certain (in double a coefficient within E of zero is rare, and this test is cheaper).
template <class Real, class Bound>
[[gnu::always_inline]] inline bool isolatedBracket(const Real* c, int d, const Bound& bound, bool bracket) {
  if constexpr (Bound::kIsolatedBySigns) return isolatedBySigns(c, d, bound);
  else return bracket && certainSignChanges(c, d, bound) == 1;
}

// r(t) by Volk–Schumaker (Bound::evaluation bounds its rounding).
template <class Real> [[gnu::always_inline]] inline double evaluate(const Real* c, int d, double t) {
  using P = WorkingPrecision<Real>;
  return P::value(evaluateBernstein(c, d, P::fromParam(t)));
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

// The finder's state (GLSL twin: certifiedFirstRootWidths' locals): base, r on [a, b], and its
// bound; c, r on [lo, hi] (the part the subdivision holds), and its bound e. Invariant: every
// part of [a, lo) holds no root, for certain.
template <class Real, int N, class Bound> struct Subdivision {
  std::array<Real, N> base{}, c{};
  Bound baseBound{}, e{};
  double a = 0.0, b = 1.0, lo = 0.0, hi = 1.0;
};

// base = r on [a, b] and its bounds, by a split at b (the left part) then at a / b (the right).
template <class Real, int N, class Bound>
[[gnu::always_inline]] inline void restrictWithBound(const Real* original, int d, const Bound& bound,
                                                     Subdivision<Real, N, Bound>& s) {
  using P = WorkingPrecision<Real>;
  for (int k = 0; k <= d; ++k) s.base[static_cast<std::size_t>(k)] = original[k];
  s.baseBound = bound;
  std::array<Real, N> left{};
  Bound unused;
  if (s.b < 1.0) {
    s.baseBound.split(s.base.data(), d, P::param(s.b), s.baseBound, unused);
    deCasteljauSplit(s.base.data(), d, P::param(s.b), left.data()); // left: r on [0, b]
    s.base = left;
  }
  if (s.a > 0.0) {
    s.baseBound.split(s.base.data(), d, P::param(s.a / s.b), unused, s.baseBound);
    deCasteljauSplit(s.base.data(), d, P::param(s.a / s.b), left.data()); // base: r on [a, b]
  }
}

// One step of the subdivision: one split, of base (restart: on to [hi, b]) or of c at its
// polygon's zero t, and of its bound; c, e and [lo, hi] become the part kept. The left part is
// left behind only when all its coefficients have one certain sign (no root in it, for certain).
template <class Real, int N, class Bound>
[[gnu::always_inline]] inline void subdivisionStep(Subdivision<Real, N, Bound>& s, int d, bool restart, double t) {
  using P = WorkingPrecision<Real>;
  std::array<Real, N> source = restart ? s.base : s.c, left{};
  const double width = s.hi - s.lo;
  const double at = restart ? P::param((s.hi - s.a) / (s.b - s.a)) : P::param(std::clamp(t, 1.0 / 64.0, 63.0 / 64.0));
  Bound leftBound, rightBound;
  (restart ? s.baseBound : s.e).split(source.data(), d, at, leftBound, rightBound);
  deCasteljauSplit(source.data(), d, at, left.data()); // source: the right part
  const double mid = restart ? s.hi : s.lo + at * width;
  const int s0 = sign(P::value(left[0]), leftBound.at(0));
  bool oneSign = s0 != 0;
  for (int k = 1; k <= d && oneSign; ++k)
    oneSign = sign(P::value(left[static_cast<std::size_t>(k)]), leftBound.at(k)) == s0;
  const bool keepLeft = !restart && !oneSign;
  s.c = keepLeft ? left : source;
  s.e = keepLeft ? leftBound : rightBound;
  const double lo = restart ? s.hi : keepLeft ? s.lo : mid;
  s.hi = restart ? s.b : keepLeft ? mid : s.hi;
  s.lo = lo;
}

// A root at pinW whose position the signs of r check. onC (isolated: pinW is the only root of
// c's [lo, hi], for certain): c has c_0's certain sign at pinW − isolatedDelta and c_d's at
// pinW + isolatedDelta. Else (every part of [a, pinLo) excluded): pinW − δ <= pinLo, and base
// has certain, opposite signs at pinW ∓ δ, which puts the first root between them. within: the
// width the root is pinned to.
template <class Real, int N, class Bound>
[[gnu::always_inline]] inline bool pinCertain(const Subdivision<Real, N, Bound>& s, int d, bool onC, double pinW,
                                              double pinLo, double delta, double isolatedDelta, double& within) {
  using P = WorkingPrecision<Real>;
  const double x0 = onC ? s.lo : s.a, x1 = onC ? s.hi : s.b;
  const Real* poly = onC ? s.c.data() : s.base.data();
  const Bound& polyBound = onC ? s.e : s.baseBound;
  const double width = onC ? isolatedDelta : delta;
  within = width;
  const double l = P::param((pinW - width - x0) / (x1 - x0)), r = P::param((pinW + width - x0) / (x1 - x0));
  const int sl = l <= 0.0 ? sign(P::value(poly[0]), polyBound.at(0))
                          : sign(evaluate(poly, d, l), polyBound.evaluation(poly, d, l));
  const int sr = r >= 1.0 ? sign(P::value(poly[d]), polyBound.at(d))
                          : sign(evaluate(poly, d, r), polyBound.evaluation(poly, d, r));
  const int s0 = sign(P::value(s.c[0]), s.e.at(0));
  return onC ? sl == s0 && sr == -s0 : pinW - delta <= pinLo && sl * sr < 0;
}

// The finder itself, on arrays of capacity N > d (GLSL twin: certifiedFirstRootWidths, the same
// steps in the same order). Always inlined, so that the wrappers below with a constant d get
// loops of constant length over arrays that fit in registers (as the GLSL twin's MAX_DEGREE
// does): the CPU renderer's rays run several times faster so.
// The steps: base = r on [a, b]; subdivision until the interval is excluded, narrower than the
// tolerance, isolated, or pinned at an end whose sign is uncertain; an isolated root's Newton
// iterate, certain where its interval is narrower than 2 isolatedDelta; else the root's
// position checked by signs (pinCertain).
template <class Real, int N, class Bound>
[[gnu::always_inline]] inline CertifiedRoot firstRoot(const Real* coefficients, int d, double a, double b,
                                                      const Bound& bound, const CertifiedOptions& opt) {
  using P = WorkingPrecision<Real>;
  CertifiedRoot result;
  if (!(a < b)) return result;
  Subdivision<Real, N, Bound> s;
  s.a = s.lo = a;
  s.b = s.hi = b;
  const auto uncertain = [&](double w, bool touching) {
    result.certainty = Certainty::Uncertain;
    result.found = w >= 0.0;
    result.w = w;
    result.next = w >= 0.0 ? w : s.hi; // no bracket to go past: the caller steps past w
    result.touching = touching;
    return result;
  };
  if (!bound.finite()) return uncertain(-1.0, false);
  // Convex hull on the whole ray: one certain sign, no root anywhere.
  if (certainPolygonZero(coefficients, d, bound) < 0.0) return result;
  restrictWithBound(coefficients, d, bound, s);
  s.c = s.base;
  s.e = s.baseBound;
  const double delta = opt.positionWidth;
  const double isolatedDelta = opt.isolatedPositionWidth >= 0.0 ? opt.isolatedPositionWidth : delta;
  double t = -1.0, pinLo = a, pinW = a, pinNext = b;
  bool isolated = false, pin = false, narrow = false; // pin: a root whose position pinCertain checks
  for (; result.steps < opt.maxSteps; ++result.steps) {
    t = certainPolygonZero(s.c.data(), d, s.e);
    const bool restart = t < 0.0;
    if (restart && s.hi >= b) return result; // every part of [a, b] excluded with certainty
    const double width = s.hi - s.lo;
    if (!restart) {
      if (t == 0.0) { // r(lo)'s sign is uncertain: a root at lo?
        pin = true;
        pinLo = pinW = s.lo;
        pinNext = s.lo + delta;
        break;
      }
      const bool bracket =
          sign(P::value(s.c[0]), s.e.at(0)) * sign(P::value(s.c[static_cast<std::size_t>(d)]), s.e.at(d)) < 0;
      if (width <= opt.tolerance) {
        const double w = s.lo + t * width;
        if (bracket) {
          result.found = true;
          result.w = w;
          result.next = s.hi;
          result.within = width;
          return result;
        }
        pin = narrow = true; // a touching ray, or a crossing whose end signs are uncertain
        pinLo = s.lo;
        pinW = w;
        pinNext = std::max(s.hi, w + delta);
        break;
      }
      if (isolatedBracket(s.c.data(), d, s.e, bracket)) {
        isolated = true;
        break;
      }
    }
    subdivisionStep(s, d, restart, t);
  }
  if (!pin && !isolated) { // out of steps
    t = certainPolygonZero(s.c.data(), d, s.e);
    return uncertain(t >= 0.0 ? s.lo + t * (s.hi - s.lo) : -1.0, false);
  }
  bool onC = false; // the check evaluates c on [lo, hi] (isolated), else base on [a, b]
  if (!pin) {
    const double width = s.hi - s.lo;
    const double w = s.lo + newtonBisection<Real, N>(s.c.data(), d, t, opt.tolerance / width) * width;
    if (width <= 2.0 * isolatedDelta) {
      result.found = true;
      result.w = w;
      result.next = s.hi; // the only root of [lo, hi]
      result.within = width;
      return result;
    }
    onC = Bound::kIsolatedBySigns || allSignsCertain(s.c.data(), d, s.e);
    pinLo = s.lo;
    pinW = w;
    pinNext = onC ? s.hi : w + delta;
  }
  double within = 0.0;
  if (!pinCertain(s, d, onC, pinW, pinLo, delta, isolatedDelta, within)) return uncertain(pinW, narrow);
  result.within = within;
  result.found = true;
  result.w = pinW;
  result.next = pinNext;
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
