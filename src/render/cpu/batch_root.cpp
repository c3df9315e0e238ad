// The lockstep certified finder (batch_root.h; its lane-wise helpers: batch_lanes-inl.h; the
// contractions around it: batch_contract.cpp; the choice of target: batch_dispatch.cpp). Each
// step here is the lane-wise form of the scalar one of the same name in core/certified_root.h;
// read them side by side. A lane's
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

#include "render/cpu/batch_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace sc::cpu::HWY_NAMESPACE {
namespace {

using namespace lanes_detail; // NOLINT: the lane helpers of this target

// What the scalar finder returns, per lane; written by finish() once a lane is done.
struct Answers {
  HWY_ALIGN double found[kLanes], w[kLanes], next[kLanes], within[kLanes], uncertain[kLanes], touching[kLanes],
      steps[kLanes];
};

// kDegree > 0: the finder of that degree, with loops of constant length (unrolled, as the scalar
// finder's specialisations are); 0: any degree (rays.degree).
// The scalar finder's steps: start() (its restrictWithBound), subdivide() (the loop and its
// subdivisionStep, step()), then confirm(): Newton for the isolated lanes, and pinCertain for
// every lane that left the loop with a root whose position its signs must check.
template <int kDegree> class Lockstep {
  using R = Rows<(kDegree > 0 ? kDegree + 1 : kCapacity)>;

public:
  Lockstep(const RayBatch& rays, int first, const CertifiedOptions& opt)
      : m_deg(kDegree > 0 ? kDegree : rays.degree), m_opt(opt),
        m_isolatedDelta(opt.isolatedPositionWidth >= 0.0 ? opt.isolatedPositionWidth : opt.positionWidth) {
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
    m_lo = m_hi = m_baseE = m_isoLo = m_isoHi = m_isoT = m_isoE = m_pinLo = m_pinW = m_pinNext = zero;
    hn::Store(zero, d, m_out.found);
    hn::Store(hn::Set(d, -1.0), d, m_out.w);
    hn::Store(hn::Set(d, -1.0), d, m_out.next);
    hn::Store(zero, d, m_out.within);
    hn::Store(zero, d, m_out.uncertain);
    hn::Store(zero, d, m_out.touching);
    hn::Store(zero, d, m_out.steps);
    m_active = hn::Lt(m_a, m_b); // !(a < b): no root, certain
    m_isolated = m_pinned = m_pinOnC = m_pinNarrow = hn::FirstN(d, 0);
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
      r.within = m_out.within[l];
      r.certainty = m_out.uncertain[l] != 0.0 ? Certainty::Uncertain : Certainty::Certain;
      r.touching = m_out.touching[l] != 0.0;
      r.steps = static_cast<int>(m_out.steps[l]);
    }
  }

private:
  // Ends the lanes in m: their answer (found, w, next, within), certain or not, touching where
  // the mask says.
  void finish(M m, M found, V w, V next, V within, bool uncertain, M touching) {
    const D d;
    if (hn::AllFalse(d, m)) return; // most steps end no lane; masked stores are slow

    const V one = hn::Set(d, 1.0);
    hn::BlendedStore(hn::IfThenElseZero(found, one), m, d, m_out.found);
    hn::BlendedStore(w, m, d, m_out.w);
    hn::BlendedStore(next, m, d, m_out.next);
    hn::BlendedStore(within, m, d, m_out.within);
    if (uncertain) hn::BlendedStore(one, m, d, m_out.uncertain);
    hn::BlendedStore(hn::IfThenElseZero(touching, one), m, d, m_out.touching);
    hn::BlendedStore(hn::Set(d, static_cast<double>(m_step)), m, d, m_out.steps);
    m_active = hn::AndNot(m, m_active);
  }
  void finishCertain(M m, V w, V next, V within) {
    finish(m, m, w, next, within, false, hn::FirstN(D(), 0));
  }
  // The scalar finder's uncertain(w): found where w >= 0, next = w there, else the bracket's end.
  void finishUncertain(M m, V w, M touching) {
    const M found = hn::Ge(w, hn::Zero(D()));
    finish(m, found, w, select(found, w, m_hi), hn::Zero(D()), true, touching);
  }
  void finishNoRoot(M m) {
    const D d;
    finish(m, hn::FirstN(d, 0), hn::Set(d, -1.0), hn::Set(d, -1.0), hn::Zero(d), false, hn::FirstN(d, 0));
  }

  // Before the loop: the bound's check, the whole-ray hull test, and base = r on [a, b].
  void start() {
    const D d;
    m_hi = m_b; // uncertain(-1) before the loop reports next = hi = b
    const M finite = hn::IsFinite(m_e);
    finishUncertain(hn::AndNot(finite, m_active), hn::Set(d, -1.0), hn::FirstN(d, 0));
    finishNoRoot(hn::And(m_active, hn::Lt(certainPolygonZero(m_base, m_deg, m_e), hn::Zero(d))));
    m_baseE = m_e;
    const V one = hn::Set(d, 1.0), zero = hn::Zero(d);
    const M cutEnd = hn::And(m_active, hn::Lt(m_b, one));
    if (!hn::AllFalse(d, cutEnd)) {
      m_baseE = select(cutEnd, splitBound(m_baseE, m_deg, maxAbs(m_base, m_deg)), m_baseE);
      R right = m_base, left;
      deCasteljauSplit(right, m_deg, m_b, left); // left: r on [0, b]
      blend(cutEnd, left, m_base);
    }
    const M cutStart = hn::And(m_active, hn::Gt(m_a, zero));
    if (!hn::AllFalse(d, cutStart)) {
      m_baseE = select(cutStart, splitBound(m_baseE, m_deg, maxAbs(m_base, m_deg)), m_baseE);
      R right = m_base, left;
      deCasteljauSplit(right, m_deg, hn::Div(m_a, m_b), left); // right: r on [a, b]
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

  // The loop of the scalar finder: one split per step, until every lane is done, isolated or
  // pinned.
  void subdivide() {
    const D d;
    const V zero = hn::Zero(d), tol = hn::Set(d, m_opt.tolerance), delta = hn::Set(d, m_opt.positionWidth);
    for (m_step = 0; m_step < m_opt.maxSteps && !hn::AllFalse(d, m_active); ++m_step) {
      const V t = certainPolygonZero(m_c, m_deg, m_e);
      const M restart = hn::Lt(t, zero);
      finishNoRoot(hn::And(m_active, hn::And(restart, hn::Ge(m_hi, m_b))));
      const V width = hn::Sub(m_hi, m_lo);
      const M polygon = hn::AndNot(restart, m_active);
      // r(lo)'s sign is uncertain: a root at lo?
      pin(hn::And(polygon, hn::Eq(t, zero)), m_lo, m_lo, hn::Add(m_lo, delta), hn::FirstN(d, 0));
      const M open = hn::And(polygon, hn::Ne(t, zero));
      const M bracket = hn::Lt(hn::Mul(signOf(m_c.at(0), m_e), signOf(m_c.at(m_deg), m_e)), zero);
      const M narrow = hn::And(open, hn::Le(width, tol));
      const V w = hn::Add(m_lo, hn::Mul(t, width));
      finishCertain(hn::And(narrow, bracket), w, m_hi, width);
      const M narrowPin = hn::AndNot(bracket, narrow); // a touching ray, or uncertain end signs
      pin(narrowPin, m_lo, w, hn::Max(m_hi, hn::Add(w, delta)), narrowPin);
      const M candidate = hn::And(hn::AndNot(narrow, open), bracket);
      if (!hn::AllFalse(d, candidate))
        isolate(hn::And(candidate, hn::Eq(certainSignChanges(m_c, m_deg, m_e), hn::Set(d, 1.0))), t);
      if (hn::AllFalse(d, m_active)) break;
      step(restart, t, width);
    }
    // Out of steps: uncertain, at the polygon's zero if there is one.
    if (!hn::AllFalse(d, m_active)) {
      const V t = certainPolygonZero(m_c, m_deg, m_e);
      finishUncertain(m_active,
                      select(hn::Ge(t, zero), hn::Add(m_lo, hn::Mul(t, hn::Sub(m_hi, m_lo))), hn::Set(d, -1.0)),
                      hn::FirstN(d, 0));
    }
  }

  // Lanes whose bracket holds exactly one root leave the loop for Newton (confirm()).
  void isolate(M m, V t) {
    if (hn::AllFalse(D(), m)) return;
    blend(m, m_c, m_iso);
    m_isoE = select(m, m_e, m_isoE);
    m_isoLo = select(m, m_lo, m_isoLo);
    m_isoHi = select(m, m_hi, m_isoHi);
    m_isoT = select(m, t, m_isoT);
    m_isolated = hn::Or(m_isolated, m);
    hn::BlendedStore(hn::Set(D(), static_cast<double>(m_step)), m, D(), m_out.steps);
    m_active = hn::AndNot(m, m_active);
  }

  // Lanes with a root at w whose position pinCertain checks (confirm()): every part of
  // [a, lo) excluded, on to the check with base's signs (or c's, where m_pinOnC).
  void pin(M m, V lo, V w, V next, M narrow) {
    if (hn::AllFalse(D(), m)) return;
    m_pinLo = select(m, lo, m_pinLo);
    m_pinW = select(m, w, m_pinW);
    m_pinNext = select(m, next, m_pinNext);
    m_pinNarrow = hn::Or(hn::AndNot(m, m_pinNarrow), hn::And(m, narrow));
    m_pinned = hn::Or(m_pinned, m);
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
    deCasteljauSplit(source, m_deg, at, left); // source: the right part
    const V mid = select(restart, m_hi, hn::Add(m_lo, hn::Mul(at, width)));
    // The left part is left behind only when it holds no root for certain.
    const V s0 = signOf(left.at(0), e);
    M oneSign = hn::AndNot(restart, hn::Ne(s0, hn::Zero(d)));
    for (int k = 1; k <= m_deg && !hn::AllFalse(d, oneSign); ++k)
      oneSign = hn::And(oneSign, hn::Eq(signOf(left.at(k), e), s0));
    const M keepLeft = hn::AndNot(oneSign, hn::Not(restart));
    if (!hn::AllFalse(d, keepLeft)) blend(keepLeft, left, m_c);
    m_e = e;
    const V lo = select(restart, m_hi, select(keepLeft, m_lo, mid));
    m_hi = select(restart, m_b, select(keepLeft, mid, m_hi));
    m_lo = lo;
  }

  // After the loop: the isolated lanes' Newton iterate (certain where their interval is
  // narrower than 2 isolatedDelta, else pinned), then every pinned lane's check.
  void confirm() {
    const D d;
    const V steps = hn::Load(d, m_out.steps); // the steps the lanes left the loop at
    const M left = hn::Or(m_isolated, m_pinned);
    if (hn::AllFalse(d, left)) return;
    if (!hn::AllFalse(d, m_isolated)) {
      const V width = hn::Sub(m_isoHi, m_isoLo);
      const V local = newtonBisection(m_iso, m_deg, m_isoT, hn::Div(hn::Set(d, m_opt.tolerance), width), m_isolated);
      const V w = hn::Add(m_isoLo, hn::Mul(local, width));
      const M narrow = hn::And(m_isolated, hn::Le(width, hn::Set(d, 2.0 * m_isolatedDelta)));
      m_active = narrow;
      finishCertain(narrow, w, m_isoHi, width);
      const M rest = hn::AndNot(narrow, m_isolated);
      m_pinOnC = hn::And(rest, allSignsCertain(m_iso, m_deg, m_isoE));
      m_active = rest;
      pin(rest, m_isoLo, w, select(m_pinOnC, m_isoHi, hn::Add(w, hn::Set(d, m_opt.positionWidth))), hn::FirstN(d, 0));
    }
    pinCertain();
    hn::Store(select(left, steps, hn::Load(d, m_out.steps)), d, m_out.steps);
  }

  // certified::pinCertain on the pinned lanes, then their answers.
  void pinCertain() {
    const D d;
    if (hn::AllFalse(d, m_pinned)) return;
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0), delta = hn::Set(d, m_opt.positionWidth);
    const M onC = m_pinOnC;
    R poly = m_base;
    blend(onC, m_iso, poly);
    const V polyE = select(onC, m_isoE, m_baseE);
    const V x0 = select(onC, m_isoLo, m_a), x1 = select(onC, m_isoHi, m_b);
    const V width = select(onC, hn::Set(d, m_isolatedDelta), delta);
    const V l = hn::Div(hn::Sub(hn::Sub(m_pinW, width), x0), hn::Sub(x1, x0));
    const V r = hn::Div(hn::Sub(hn::Add(m_pinW, width), x0), hn::Sub(x1, x0));
    const V bound = evaluationBound(polyE, m_deg, maxAbs(poly, m_deg)); // UniformBound::evaluation
    const V sl = select(hn::Le(l, zero), signOf(poly.at(0), polyE), signOf(evaluateBernstein(poly, m_deg, l), bound));
    const V sr =
        select(hn::Ge(r, one), signOf(poly.at(m_deg), polyE), signOf(evaluateBernstein(poly, m_deg, r), bound));
    const V s0 = signOf(m_iso.at(0), m_isoE);
    const M isolatedOk = hn::And(hn::Eq(sl, s0), hn::Eq(sr, hn::Neg(s0)));
    const M pinnedOk = hn::And(hn::Le(hn::Sub(m_pinW, delta), m_pinLo), hn::Lt(hn::Mul(sl, sr), zero));
    const M sure = hn::And(m_pinned, hn::Or(hn::And(onC, isolatedOk), hn::AndNot(onC, pinnedOk)));
    m_active = m_pinned;
    finishCertain(sure, m_pinW, m_pinNext, width);
    finishUncertain(hn::AndNot(sure, m_pinned), m_pinW, m_pinNarrow);
  }

  const int m_deg;
  const CertifiedOptions& m_opt;
  const double m_isolatedDelta;
  int m_step = 0;
  R m_base, m_c, m_iso;
  V m_a, m_b, m_e, m_lo, m_hi, m_baseE, m_isoLo, m_isoHi, m_isoT, m_isoE, m_pinLo, m_pinW, m_pinNext;
  M m_active, m_isolated, m_pinned, m_pinOnC, m_pinNarrow;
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
