// The lane-wise forms of the certified finder's helpers (core/certified_root.h,
// core/certified_bound.h), for render/cpu/batch_root.cpp's lockstep finder: each computes, lane
// by lane, what the scalar function of the same name computes, in the same order of the same
// IEEE operations. A Highway "-inl" header: included once per target from batch_root.cpp, after
// hwy/highway.h, with the target toggle of Highway's own per-target headers.
#if defined(SURFCAST_BATCH_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SURFCAST_BATCH_LANES_INL_H_
#undef SURFCAST_BATCH_LANES_INL_H_
#else
#define SURFCAST_BATCH_LANES_INL_H_
#endif

#include "core/bernstein.h"
#include "core/certified_bound.h"
#include "core/root_finder.h"

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace sc::cpu::HWY_NAMESPACE {
namespace lanes_detail {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// Row capacity: at least the lanes of any vector of this target (Lanes() may be fewer).
constexpr int kLanes = HWY_MAX_BYTES / sizeof(double) > 0 ? HWY_MAX_BYTES / sizeof(double) : 1;
inline int lanes() { return static_cast<int>(hn::Lanes(D())); }
constexpr int kCapacity = kMaxBernsteinDegree + 1;
constexpr double kUnit = WorkingPrecision<double>::unit;

// Coefficients of kLanes rays: row k holds coefficient k of every lane; N rows.
template <int N> struct Rows {
  HWY_ALIGN double v[N][kLanes];
  V at(int k) const { return hn::Load(D(), v[k]); }
  void put(int k, V x) { hn::Store(x, D(), v[k]); }
};


HWY_INLINE V select(M m, V yes, V no) { return hn::IfThenElse(m, yes, no); }

// certified::sign: 1, -1 or 0 (uncertain).
HWY_INLINE V signOf(V v, V e) {
  const D d;
  return select(hn::Gt(v, e), hn::Set(d, 1.0), hn::IfThenElseZero(hn::Lt(v, hn::Neg(e)), hn::Set(d, -1.0)));
}

template <class R> HWY_INLINE V maxAbs(const R& c, int deg) {
  V m = hn::Zero(D());
  for (int k = 0; k <= deg; ++k) m = hn::Max(m, hn::Abs(c.at(k)));
  return m;
}

// certified::splitBound, the same operations in the same order.
HWY_INLINE V splitBound(V e, int deg, V maxAbsC) {
  const D d;
  const V grow = hn::Set(d, 1.0 + 2.0 * deg * kUnit), add = hn::Set(d, 4.0 * deg * kUnit);
  return hn::Add(hn::Mul(e, grow), hn::Mul(add, maxAbsC));
}

// certified::evaluationBound, the same operations in the same order.
HWY_INLINE V evaluationBound(V e, int deg, V maxAbsC) {
  const D d;
  const V grow = hn::Set(d, 1.0 + 2.0 * deg * kUnit), add = hn::Set(d, 6.0 * deg * kUnit);
  return hn::Add(hn::Mul(e, grow), hn::Mul(add, maxAbsC));
}

// certified::certainPolygonZero for every lane: -1 (one certain sign), 0 (c_0 uncertain), or
// the control polygon's first zero.
template <class R> HWY_INLINE V certainPolygonZero(const R& c, int deg, V e) {
  const D d;
  const V s0 = signOf(c.at(0), e);
  M done = hn::Eq(s0, hn::Zero(d));
  V t = select(done, hn::Zero(d), hn::Set(d, -1.0));
  for (int k = 0; k < deg && !hn::AllTrue(d, done); ++k) {
    const V s1 = signOf(c.at(k + 1), e);
    const M unsure = hn::AndNot(done, hn::Eq(s1, hn::Zero(d)));
    t = select(unsure, hn::Set(d, static_cast<double>(k + 1) / deg), t);
    done = hn::Or(done, unsure);
    const M change = hn::AndNot(done, hn::Ne(s1, s0));
    if (!hn::AllFalse(d, change)) {
      const V here = c.at(k), next = c.at(k + 1);
      const V zero = hn::Div(hn::Add(hn::Set(d, static_cast<double>(k)), hn::Div(here, hn::Sub(here, next))),
                             hn::Set(d, static_cast<double>(deg)));
      t = select(change, zero, t);
      done = hn::Or(done, change);
    }
  }
  return t;
}

// certified::certainSignChanges: the sign changes over certain signs.
template <class R> HWY_INLINE V certainSignChanges(const R& c, int deg, V e) {
  const D d;
  const V zero = hn::Zero(d);
  V changes = zero, last = signOf(c.at(0), e);
  for (int k = 1; k <= deg; ++k) {
    const V s = signOf(c.at(k), e);
    const M known = hn::Ne(s, zero);
    changes = hn::Add(
        changes, hn::IfThenElseZero(hn::And(known, hn::And(hn::Ne(last, zero), hn::Ne(s, last))), hn::Set(d, 1.0)));
    last = select(known, s, last);
  }
  return changes;
}

// certified::allSignsCertain.
template <class R> HWY_INLINE M allSignsCertain(const R& c, int deg, V e) {
  const D d;
  M all = hn::Ne(signOf(c.at(0), e), hn::Zero(d));
  for (int k = 1; k <= deg; ++k) all = hn::And(all, hn::Ne(signOf(c.at(k), e), hn::Zero(d)));
  return all;
}

// certified::deCasteljauSplit: c becomes the part on [t, 1], left the part on [0, t].
template <class R> HWY_INLINE void deCasteljauSplit(R& c, int deg, V t, R& left) {
  const V s = hn::Sub(hn::Set(D(), 1.0), t);
  left.put(0, c.at(0));
  for (int level = 1; level <= deg; ++level) {
    V here = c.at(0);
    for (int i = 0; i <= deg - level; ++i) {
      const V next = c.at(i + 1);
      c.put(i, hn::Add(hn::Mul(s, here), hn::Mul(t, next)));
      here = next;
    }
    left.put(level, c.at(0));
  }
}

// evaluateBernstein (Volk–Schumaker; certified::evaluate).
template <class R> HWY_INLINE V evaluateBernstein(const R& c, int deg, V t) {
  const D d;
  if (deg == 0) return c.at(0);
  const V one = hn::Set(d, 1.0), s = hn::Sub(one, t);
  V power = one, binom = one, acc = hn::Mul(c.at(0), s);
  for (int k = 1; k < deg; ++k) {
    power = hn::Mul(power, t);
    binom =
        hn::Mul(hn::Mul(binom, hn::Set(d, static_cast<double>(deg - k + 1))), hn::Set(d, 1.0 / static_cast<double>(k)));
    acc = hn::Mul(hn::Add(acc, hn::Mul(hn::Mul(power, binom), c.at(k))), s);
  }
  return hn::Add(acc, hn::Mul(hn::Mul(power, t), c.at(deg)));
}

// certified::newtonBisection for the lanes in `active`; the others' results are meaningless.
template <class R> HWY_INLINE V newtonBisection(const R& c, int deg, V t, V tol, M active) {
  const D d;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5);
  V lo = zero, hi = one, result = t;
  const M increasing = hn::Gt(c.at(deg), c.at(0));
  R diff;
  for (int k = 0; k < deg; ++k) diff.put(k, hn::Sub(c.at(k + 1), c.at(k)));
  HWY_ALIGN double tols[kLanes] = {}, limits[kLanes] = {};
  hn::Store(tol, d, tols);
  for (int l = 0; l < kLanes; ++l) limits[l] = newtonStepLimit(tols[l]);
  const V limit = hn::Load(d, limits);
  M running = active, returned = hn::FirstN(d, 0);
  for (int it = 0;; ++it) {
    running =
        hn::And(running, hn::And(hn::Lt(hn::Set(d, static_cast<double>(it)), limit), hn::Gt(hn::Sub(hi, lo), tol)));
    if (hn::AllFalse(d, running)) break;
    const V f = evaluateBernstein(c, deg, t);
    const M root = hn::And(running, hn::Eq(f, zero));
    result = select(root, t, result);
    returned = hn::Or(returned, root);
    running = hn::AndNot(root, running);
    // (f > 0) == increasing, compared as 0/1 values.
    const M above = hn::Eq(hn::IfThenElseZero(hn::Gt(f, zero), one), hn::IfThenElseZero(increasing, one));
    hi = select(hn::And(running, above), t, hi);
    lo = select(hn::AndNot(above, running), t, lo);
    const V df = hn::Mul(hn::Set(d, static_cast<double>(deg)), evaluateBernstein(diff, deg - 1, t));
    V next = select(hn::Ne(df, zero), hn::Sub(t, hn::Div(f, df)), hn::Set(d, -1.0));
    next = select(hn::And(hn::Gt(next, lo), hn::Lt(next, hi)), next, hn::Mul(half, hn::Add(lo, hi)));
    const M converged = hn::And(running, hn::Lt(hn::Abs(hn::Sub(next, t)), tol));
    result = select(converged, next, result);
    returned = hn::Or(returned, converged);
    running = hn::AndNot(converged, running);
    t = select(running, next, t);
  }
  // Lanes that left the loop by its condition, not by a return: the bracket's middle.
  return select(returned, result, hn::Mul(half, hn::Add(lo, hi)));
}

} // namespace lanes_detail
} // namespace sc::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // SURFCAST_BATCH_LANES_INL_H_
