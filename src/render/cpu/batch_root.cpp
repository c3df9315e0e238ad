// The lockstep certified finder (batch_root.h; the contractions around it: batch_contract.cpp,
// the choice of target: batch_dispatch.cpp). Each finder
// function here is the lane-wise form of the scalar one of the same name in
// core/certified_root.h; read them side by side. A lane's
// state lives in rows of kLanes doubles (coefficient k of all lanes in one row), so that a
// vector is one aligned load; decisions are masks, and a lane that is done only stops
// changing its answer. Built once per target by Highway's foreach_target.
#include "render/cpu/batch_root.h"

#include "core/bernstein.h"
#include "core/root_finder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

// The targets: src/CMakeLists.txt (HWY_DISABLED_TARGETS), the same for batch_contract.cpp and
// batch_dispatch.cpp.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/cpu/batch_root.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace sc::cpu::HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// Row capacity: at least the lanes of any vector of this target (Lanes() may be fewer).
constexpr int kLanes = HWY_MAX_BYTES / sizeof(double) > 0 ? HWY_MAX_BYTES / sizeof(double) : 1;
int lanes() { return static_cast<int>(hn::Lanes(D())); }
constexpr int kCapacity = kMaxBernsteinDegree + 1;
constexpr double kUnit = WorkingPrecision<double>::unit;

// Coefficients of kLanes rays: row k holds coefficient k of every lane; N rows.
template <int N> struct Rows {
  HWY_ALIGN double v[N][kLanes];
  V at(int k) const { return hn::Load(D(), v[k]); }
  void put(int k, V x) { hn::Store(x, D(), v[k]); }
};

// What the scalar finder returns, per lane; written by finish() once a lane is done.
struct Answers {
  HWY_ALIGN double found[kLanes], w[kLanes], next[kLanes], uncertain[kLanes], touching[kLanes], steps[kLanes];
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

// certified::firstPolygonZero for every lane: -1 (one certain sign), 0 (c_0 uncertain), or
// the control polygon's first zero.
template <class R> HWY_INLINE V firstPolygonZero(const R& c, int deg, V e) {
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

// certified::signChanges: one sign change over certain signs; allCertain where every sign was.
template <class R> HWY_INLINE V signChanges(const R& c, int deg, V e, M& allCertain) {
  const D d;
  const V zero = hn::Zero(d);
  V changes = zero, last = signOf(c.at(0), e);
  allCertain = hn::Ne(last, zero);
  for (int k = 1; k <= deg; ++k) {
    const V s = signOf(c.at(k), e);
    const M known = hn::Ne(s, zero);
    allCertain = hn::And(allCertain, known);
    changes = hn::Add(
        changes, hn::IfThenElseZero(hn::And(known, hn::And(hn::Ne(last, zero), hn::Ne(s, last))), hn::Set(d, 1.0)));
    last = select(known, s, last);
  }
  return changes;
}

// certified::split: c becomes the part on [t, 1], left the part on [0, t].
template <class R> HWY_INLINE void split(R& c, int deg, V t, R& left) {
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

// certified::evaluate: r(t) by de Casteljau. Only rows 0..deg of b are written and read (GCC
// cannot see that on its scalar target and warns).
#pragma GCC diagnostic push
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <class R> HWY_INLINE V evaluateSplit(const R& c, int deg, V t) {
  R b, unused;
  for (int k = 0; k <= deg; ++k) b.put(k, c.at(k));
  split(b, deg, t, unused);
  return b.at(0);
}
#pragma GCC diagnostic pop

// evaluateBernstein (Volk–Schumaker).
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

// kDegree > 0: the finder of that degree, with loops of constant length (unrolled, as the scalar
// finder's specialisations are); 0: any degree (rays.degree).
template <int kDegree> class Lockstep {
  using R = Rows<(kDegree > 0 ? kDegree + 1 : kCapacity)>;

public:
  Lockstep(const RayBatch& rays, int first, const CertifiedOptions& opt)
      : m_deg(kDegree > 0 ? kDegree : rays.degree), m_opt(opt) {
    const D d;
    const int n = std::min(lanes(), rays.count - first);
    HWY_ALIGN double a[kLanes] = {}, b[kLanes] = {}, e[kLanes] = {};
    for (int l = 0; l < n; ++l) {
      a[l] = rays.a[first + l];
      b[l] = rays.b[first + l];
      e[l] = rays.bound[first + l];
      for (int k = 0; k <= m_deg; ++k) m_base.v[k][l] = rays.c[static_cast<std::size_t>(k) * rays.stride + first + l];
    }
    for (int l = n; l < kLanes; ++l)
      for (int k = 0; k <= m_deg; ++k) m_base.v[k][l] = 0.0;
    m_a = hn::Load(d, a);
    m_b = hn::Load(d, b);
    m_e = hn::Load(d, e);
    const V zero = hn::Zero(d);
    m_lo = m_hi = m_baseE = m_isoLo = m_isoHi = m_isoT = m_isoE = zero;
    hn::Store(zero, d, m_out.found);
    hn::Store(hn::Set(d, -1.0), d, m_out.w);
    hn::Store(hn::Set(d, -1.0), d, m_out.next);
    hn::Store(zero, d, m_out.uncertain);
    hn::Store(zero, d, m_out.touching);
    hn::Store(zero, d, m_out.steps);
    m_active = hn::Lt(m_a, m_b); // !(a < b): no root, certain
    m_isolated = m_isoAllCertain = hn::FirstN(d, 0);
  }

  void run() {
    start();
    subdivide();
    confirm();
  }

  void write(CertifiedRoot* out, int count) const {
    for (int l = 0; l < count; ++l) {
      CertifiedRoot& r = out[l];
      r.found = m_out.found[l] != 0.0;
      r.w = m_out.w[l];
      r.next = m_out.next[l];
      r.certainty = m_out.uncertain[l] != 0.0 ? Certainty::Uncertain : Certainty::Certain;
      r.touching = m_out.touching[l] != 0.0;
      r.steps = static_cast<int>(m_out.steps[l]);
    }
  }

private:
  // Ends the lanes in m: their answer (found, w, next), certain or not.
  void finish(M m, M found, V w, V next, bool uncertain, bool touching = false) {
    const D d;
    if (hn::AllFalse(d, m)) return; // most steps end no lane; masked stores are slow

    const V one = hn::Set(d, 1.0);
    hn::BlendedStore(hn::IfThenElseZero(found, one), m, d, m_out.found);
    hn::BlendedStore(w, m, d, m_out.w);
    hn::BlendedStore(next, m, d, m_out.next);
    if (uncertain) hn::BlendedStore(one, m, d, m_out.uncertain);
    if (touching) hn::BlendedStore(one, m, d, m_out.touching);
    hn::BlendedStore(hn::Set(d, static_cast<double>(m_step)), m, d, m_out.steps);
    m_active = hn::AndNot(m, m_active);
  }
  // The scalar finder's uncertain(w): found where w >= 0, next = w there, else the bracket's end.
  void finishUncertain(M m, V w, bool touching = false) {
    const M found = hn::Ge(w, hn::Zero(D()));
    finish(m, found, w, select(found, w, m_hi), true, touching);
  }
  void finishNoRoot(M m) { finish(m, hn::FirstN(D(), 0), hn::Set(D(), -1.0), hn::Set(D(), -1.0), false); }

  // Before the loop: the bound's check, the whole-ray hull test, and base = r on [a, b].
  void start() {
    const D d;
    m_hi = m_b; // uncertain(-1) before the loop reports next = hi = b
    const M finite = hn::IsFinite(m_e);
    finishUncertain(hn::AndNot(finite, m_active), hn::Set(d, -1.0));
    finishNoRoot(hn::And(m_active, hn::Lt(firstPolygonZero(m_base, m_deg, m_e), hn::Zero(d))));
    m_baseE = m_e;
    const V one = hn::Set(d, 1.0), zero = hn::Zero(d);
    const M cutEnd = hn::And(m_active, hn::Lt(m_b, one));
    if (!hn::AllFalse(d, cutEnd)) {
      m_baseE = select(cutEnd, splitBound(m_baseE, m_deg, maxAbs(m_base, m_deg)), m_baseE);
      R right = m_base, left;
      split(right, m_deg, m_b, left); // left: r on [0, b]
      blend(cutEnd, left, m_base);
    }
    const M cutStart = hn::And(m_active, hn::Gt(m_a, zero));
    if (!hn::AllFalse(d, cutStart)) {
      m_baseE = select(cutStart, splitBound(m_baseE, m_deg, maxAbs(m_base, m_deg)), m_baseE);
      R right = m_base, left;
      split(right, m_deg, hn::Div(m_a, m_b), left); // right: r on [a, b]
      blend(cutStart, right, m_base);
    }
    m_c = m_base;
    m_e = m_baseE;
    m_lo = m_a;
    m_hi = m_b;
  }

  // to_k = from_k in the lanes of m.
  void blend(M m, const R& from, R& to) const {
    for (int k = 0; k <= m_deg; ++k) to.put(k, select(m, from.at(k), to.at(k)));
  }

  // The loop of the scalar finder: one split per step, until every lane is done or isolated.
  void subdivide() {
    const D d;
    const V zero = hn::Zero(d), tol = hn::Set(d, m_opt.tolerance);
    for (m_step = 0; m_step < m_opt.maxSteps && !hn::AllFalse(d, m_active); ++m_step) {
      const V t = firstPolygonZero(m_c, m_deg, m_e);
      const M restart = hn::Lt(t, zero);
      finishNoRoot(hn::And(m_active, hn::And(restart, hn::Ge(m_hi, m_b))));
      const V width = hn::Sub(m_hi, m_lo);
      const M polygon = hn::AndNot(restart, m_active);
      finishUncertain(hn::And(polygon, hn::Eq(t, zero)), m_lo); // r(lo)'s sign is uncertain
      const M open = hn::And(polygon, hn::Ne(t, zero));
      const M bracket = hn::Lt(hn::Mul(signOf(m_c.at(0), m_e), signOf(m_c.at(m_deg), m_e)), zero);
      const M narrow = hn::And(open, hn::Le(width, tol));
      const V w = hn::Add(m_lo, hn::Mul(t, width));
      finishUncertain(hn::AndNot(bracket, narrow), w, true); // a touching ray
      finish(hn::And(narrow, bracket), hn::And(narrow, bracket), w, m_hi, false);
      const M candidate = hn::And(hn::AndNot(narrow, open), bracket);
      if (!hn::AllFalse(d, candidate)) {
        M allCertain;
        const M isolated = hn::And(candidate, hn::Eq(signChanges(m_c, m_deg, m_e, allCertain), hn::Set(d, 1.0)));
        if (!hn::AllFalse(d, isolated)) isolate(isolated, t, allCertain);
      }
      if (hn::AllFalse(d, m_active)) break;
      step(restart, t, width);
    }
    // Out of steps: uncertain, at the polygon's zero if there is one.
    if (!hn::AllFalse(d, m_active)) {
      const V t = firstPolygonZero(m_c, m_deg, m_e);
      finishUncertain(m_active,
                      select(hn::Ge(t, zero), hn::Add(m_lo, hn::Mul(t, hn::Sub(m_hi, m_lo))), hn::Set(d, -1.0)));
    }
  }

  // Lanes whose bracket holds exactly one root leave the loop for Newton (confirm()).
  void isolate(M m, V t, M allCertain) {
    blend(m, m_c, m_iso);
    m_isoE = select(m, m_e, m_isoE);
    m_isoLo = select(m, m_lo, m_isoLo);
    m_isoHi = select(m, m_hi, m_isoHi);
    m_isoT = select(m, t, m_isoT);
    m_isoAllCertain = hn::Or(hn::AndNot(m, m_isoAllCertain), hn::And(m, allCertain));
    m_isolated = hn::Or(m_isolated, m);
    hn::BlendedStore(hn::Set(D(), static_cast<double>(m_step)), m, D(), m_out.steps);
    m_active = hn::AndNot(m, m_active);
  }

  // One split per lane: of base at hi (restart on [hi, b]) or of c at the polygon's zero.
  void step(M restart, V t, V width) {
    const D d;
    // Split in place: c itself, or (where some lane restarts) c with base in those lanes.
    R& source = m_c;
    R left;
    if (!hn::AllFalse(d, restart)) blend(restart, m_base, source);
    const V at = select(restart, hn::Div(hn::Sub(m_hi, m_a), hn::Sub(m_b, m_a)),
                        hn::Min(hn::Max(t, hn::Set(d, 1.0 / 64.0)), hn::Set(d, 63.0 / 64.0)));
    const V e = splitBound(select(restart, m_baseE, m_e), m_deg, maxAbs(source, m_deg));
    split(source, m_deg, at, left); // source: the right part
    const V mid = select(restart, m_hi, hn::Add(m_lo, hn::Mul(at, width)));
    // The left part is skipped only when it holds no root for certain.
    const V s0 = signOf(left.at(0), e);
    M excluded = hn::AndNot(restart, hn::Ne(s0, hn::Zero(d)));
    for (int k = 1; k <= m_deg && !hn::AllFalse(d, excluded); ++k)
      excluded = hn::And(excluded, hn::Eq(signOf(left.at(k), e), s0));
    const M takeLeft = hn::AndNot(excluded, hn::Not(restart));
    if (!hn::AllFalse(d, takeLeft)) blend(takeLeft, left, m_c);
    m_e = e;
    const V lo = select(restart, m_hi, select(takeLeft, m_lo, mid));
    m_hi = select(restart, m_b, select(takeLeft, mid, m_hi));
    m_lo = lo;
  }

  // The isolated lanes: Newton to the root, then its position within δ, certified.
  void confirm() {
    const D d;
    if (hn::AllFalse(d, m_isolated)) return;
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
    const V width = hn::Sub(m_isoHi, m_isoLo);
    const V local = newtonBisection(m_iso, m_deg, m_isoT, hn::Div(hn::Set(d, m_opt.tolerance), width), m_isolated);
    const V w = hn::Add(m_isoLo, hn::Mul(local, width));
    // finish() records m_step; these lanes keep the step they left the loop at (isolate()).
    const V steps = hn::Load(d, m_out.steps);
    m_hi = m_isoHi;
    const M narrow = hn::Le(width, hn::Set(d, 2.0 * m_opt.positionWidth));
    const V delta = hn::Div(hn::Set(d, m_opt.positionWidth), width);
    const V s0 = signOf(m_iso.at(0), m_isoE);
    const V left0 = hn::Sub(local, delta), right0 = hn::Add(local, delta);
    const V bound = splitBound(m_isoE, m_deg, maxAbs(m_iso, m_deg)); // UniformBound::evaluation
    const M leftOk = hn::Or(hn::Le(left0, zero), hn::Eq(signOf(evaluateSplit(m_iso, m_deg, left0), bound), s0));
    const M rightOk =
        hn::Or(hn::Ge(right0, one), hn::Eq(signOf(evaluateSplit(m_iso, m_deg, right0), bound), hn::Neg(s0)));
    const M sure = hn::Or(narrow, hn::And(m_isoAllCertain, hn::And(leftOk, rightOk)));
    m_active = m_isolated;
    finish(hn::And(m_isolated, sure), m_isolated, w, m_isoHi, false);
    finishUncertain(hn::AndNot(sure, m_isolated), w);
    hn::Store(select(m_isolated, steps, hn::Load(d, m_out.steps)), d, m_out.steps);
  }

  const int m_deg;
  const CertifiedOptions& m_opt;
  int m_step = 0;
  R m_base, m_c, m_iso;
  V m_a, m_b, m_e, m_lo, m_hi, m_baseE, m_isoLo, m_isoHi, m_isoT, m_isoE;
  M m_active, m_isolated, m_isoAllCertain;
  Answers m_out;
};

template <int kDegree> void firstRootsOfDegree(const RayBatch& rays, const CertifiedOptions& opt, CertifiedRoot* out) {
  const int width = lanes();
  for (int first = 0; first < rays.count; first += width) {
    Lockstep<kDegree> chunk(rays, first, opt);
    chunk.run();
    chunk.write(out + first, std::min(width, rays.count - first));
  }
}

template <int... D>
void dispatch(std::integer_sequence<int, D...>, const RayBatch& rays, const CertifiedOptions& opt, CertifiedRoot* out) {
  using Finder = void (*)(const RayBatch&, const CertifiedOptions&, CertifiedRoot*);
  static constexpr Finder finders[] = {&firstRootsOfDegree<D + 1>...};
  finders[rays.degree - 1](rays, opt, out);
}

} // namespace

// The degrees the scalar finder specialises (certified::kSpecialisedDegrees), then any degree.
void LockstepFirstRoots(const RayBatch& rays, const CertifiedOptions& opt, CertifiedRoot* out) {
  if (rays.degree >= 1 && rays.degree <= certified::kSpecialisedDegrees)
    dispatch(std::make_integer_sequence<int, certified::kSpecialisedDegrees>{}, rays, opt, out);
  else firstRootsOfDegree<0>(rays, opt, out);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

} // namespace sc::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
