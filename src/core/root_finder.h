// The first root of a Bernstein polynomial in an interval (docs/method.md §5).
//
// Mørken & Reimers (Math. Comp. 76, 2007): the first zero of the control polygon (k/d, c_k)
// converges quadratically to the first zero of the polynomial when the polynomial is
// subdivided there. Here:
//   1. restrict r to the clip interval [a, b] (two de Casteljau splits);
//   2. if all c_k have one strict sign there is no root (convex hull): done, or restart on
//      the rest of the ray;
//   3. if exactly one sign change and c_0, c_d differ in sign, the root is isolated: finish with
//      safeguarded Newton (bisection fallback), O(d) per step;
//   4. else split at t* = the control polygon's first zero; continue in the left part if it may
//      hold a root (its coefficients are not all of c_0's strict sign), postponing the right part.
// When a part turns out to hold no root, the search restarts on the rest of the ray (from the
// part's right end to b), so spurious sign changes in a left part never hide a root to its
// right; this needs no stack, which suits the GPU twin. Even-multiplicity roots (tangent rays, singular
// curves) have no sign change at the root; the polygon still dips through zero until the
// subintervals are narrower than the tolerance, so they are found as long as the polygon does.
// Templated on the real type: this is the CPU twin of the GLSL root finder.
#pragma once

#include "core/bernstein.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sc {

template <class Real> struct RootFinderOptions {
  Real tolerance = Real(1e-12);                                        // width in w at which a root counts as found
  Real zeroRelative = Real(64) * std::numeric_limits<Real>::epsilon(); // |c| below this × scale is zero
  int maxSteps = 200;                                                  // subdivision steps, all branches together
};

template <class Real> struct RootResult {
  bool found = false;
  Real w = Real(0);
  int steps = 0;
};

namespace detail {

template <class Real> int sign(Real v, Real zero) { return v > zero ? 1 : (v < -zero ? -1 : 0); }

template <class Real> int signChanges(const Real* c, int d, Real zero) {
  int changes = 0;
  int last = sign(c[0], zero);
  for (int k = 1; k <= d; ++k) {
    const int s = sign(c[k], zero);
    if (s == 0) continue;
    if (last != 0 && s != last) ++changes;
    last = s;
  }
  return changes;
}

// Position in [0,1] of the first zero of the control polygon, or -1 when it has none.
template <class Real> Real firstPolygonZero(const Real* c, int d, Real zero) {
  const int s0 = sign(c[0], zero);
  if (s0 == 0) return Real(0);
  for (int k = 0; k < d; ++k) {
    const int s1 = sign(c[k + 1], zero);
    if (s1 == 0) return static_cast<Real>(k + 1) / static_cast<Real>(d);
    if (s1 != s0) return (static_cast<Real>(k) + c[k] / (c[k] - c[k + 1])) / static_cast<Real>(d);
  }
  return Real(-1);
}

} // namespace detail

// The step limit of the safeguarded Newton iterations (both CPU root finders and
// shaders/lib/root_finder.glsl, which computes the same number): the halvings that take a
// bracket of width 1 below tol, plus 4. Newton steps outside the bracket fall back to
// bisection, so a root is pinned within the limit even where Newton converges only linearly
// (a multiple root). Float's tolerance 1e-6: 24 steps; double's 1e-12: 44.
inline int newtonStepLimit(double tol) {
  // The least h with 2^-h <= tol (at most 1100): tol = m 2^e with m in [0.5, 1) gives h = 1 - e
  // (exactly, also where m = 0.5), read off the exponent instead of halving 40 times a root.
  if (!(tol > 0.0)) return 1100 + 4;
  if (tol >= 1.0) return 4;
  int e = 0;
  std::frexp(tol, &e);
  return std::min(1 - e, 1100) + 4;
}

namespace detail {

// Newton's method bracketed in [0,1] where c_0 and c_d differ in sign (one root inside).
template <class Real> Real newtonBisection(const Real* c, int d, Real t, Real tol) {
  Real lo = 0, hi = 1;
  const bool increasing = c[d] > c[0];
  const int limit = newtonStepLimit(static_cast<double>(tol));
  for (int it = 0; it < limit && hi - lo > tol; ++it) {
    const Real f = evaluateBernstein(c, d, t);
    if (f == Real(0)) return t;
    if ((f > Real(0)) == increasing) hi = t;
    else lo = t;
    const Real df = evaluateBernsteinDerivative(c, d, t);
    Real next = df != Real(0) ? t - f / df : Real(-1);
    if (!(next > lo && next < hi)) next = Real(0.5) * (lo + hi);
    if (std::fabs(next - t) < tol) return next;
    t = next;
  }
  return Real(0.5) * (lo + hi);
}

} // namespace detail

// First root of r(w) = Σ c_k B^d_k(w) in [a, b] within [0, 1].
template <class Real>
RootResult<Real> firstRoot(const Real* coefficients, int d, Real a, Real b, const RootFinderOptions<Real>& opt = {}) {
  RootResult<Real> result;
  if (!(a < b)) return result;
  std::array<Real, kMaxBernsteinDegree + 1> original{}, c{}, left{}, right{};
  Real scale = 0;
  for (int k = 0; k <= d; ++k) {
    original[static_cast<std::size_t>(k)] = coefficients[k];
    scale = std::max(scale, std::fabs(coefficients[k]));
  }
  if (scale == Real(0)) return result; // r vanishes on the whole ray: no isolated hit
  const Real zero = opt.zeroRelative * scale;
  // Convex hull on the whole ray first: one strict sign there means no root anywhere, without
  // paying for the restriction to [a, b].
  if (detail::firstPolygonZero(original.data(), d, zero) < Real(0)) return result;
  // base: r on [a, b]; a restart on the rest of the ray [hi, b] is one split of it.
  std::array<Real, kMaxBernsteinDegree + 1> base = original;
  restrictBernstein(base.data(), d, a, b);
  c = base;
  Real lo = a, hi = b;

  for (; result.steps < opt.maxSteps; ++result.steps) {
    const Real t = detail::firstPolygonZero(c.data(), d, zero);
    if (t < Real(0)) {
      // One strict sign: no root in [lo, hi], nor (invariant) anywhere in [a, hi). Continue on
      // the rest of the ray.
      if (hi >= b) return result;
      deCasteljauSplit(base.data(), d, (hi - a) / (b - a), left.data(), c.data());
      lo = hi;
      hi = b;
      continue;
    }
    const Real width = hi - lo;
    if (t == Real(0) || width <= opt.tolerance) {
      result.found = true;
      result.w = lo + t * width;
      return result;
    }
    if (detail::signChanges(c.data(), d, zero) == 1 &&
        detail::sign(c[0], zero) * detail::sign(c[static_cast<std::size_t>(d)], zero) < 0) {
      result.found = true;
      result.w = lo + detail::newtonBisection(c.data(), d, t, opt.tolerance / width) * width;
      return result;
    }
    // Split at the polygon's first zero, kept away from the ends so each step shrinks.
    const Real split = std::clamp(t, Real(1) / Real(64), Real(63) / Real(64));
    deCasteljauSplit(c.data(), d, split, left.data(), right.data());
    const Real mid = lo + split * width;
    const int s0 = detail::sign(left[0], zero);
    bool leftMayHoldRoot = false;
    for (int k = 1; k <= d; ++k)
      leftMayHoldRoot = leftMayHoldRoot || detail::sign(left[static_cast<std::size_t>(k)], zero) != s0;
    if (leftMayHoldRoot) {
      c = left;
      hi = mid;
    } else {
      c = right;
      lo = mid;
    }
  }
  // Out of steps (a cluster of near-roots): the polygon still reaches zero here, so report it.
  const Real t = detail::firstPolygonZero(c.data(), d, zero);
  if (t >= Real(0)) {
    result.found = true;
    result.w = lo + t * (hi - lo);
  }
  return result;
}

} // namespace sc
