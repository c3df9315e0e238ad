#include "render/certified_frame_plan.h"

namespace sc {
namespace {

// Float stays while it redoes at most this share of a frame's rays (where float and double cost
// the same: docs/benchmarks.md, "Behind the code"); above, double for kDoubleFrames frames.
constexpr double kFloatEnough = 0.10;
constexpr int kDoubleFrames = 32;
// Below degree 13, after a frame where more than this share of the rays needed the halves, the
// next kHalvesFirstFrames frames search the halves alone.
constexpr double kHalvesFirstShare = 0.02;
constexpr int kHalvesFirstFrames = 32;

} // namespace

bool CertifiedFramePlan::usesDouble() const {
  switch (m_precision) {
  case GpuPrecision::Float: return false;
  case GpuPrecision::Double: return true;
  case GpuPrecision::Auto: break;
  }
  return m_fastDouble && m_frameDouble; // certified in double where fp64 is fast and float needs it
}

bool CertifiedFramePlan::weighsPrecision(const FrameRequest& frame) const {
  return certified() && m_fastDouble && frame.frameOfSequence && !frame.compositing;
}

bool CertifiedFramePlan::adaptsHalves(const FrameRequest& frame) const {
  return certified() && frame.frameOfSequence && !frame.compositing && localBounds(frame.degree) &&
         frame.degree < kHalvesFirstMinDegree;
}

bool CertifiedFramePlan::countsHalves() const {
  // Only where root.frag gives such rays depths of their own: after the whole window.
  return (weighsPrecision(m_frame) || m_countHalves || adaptsHalves(m_frame)) && localBounds(m_frame.degree) &&
         !halvesFirst(m_frame.degree);
}

void CertifiedFramePlan::enterScene(const FrameRequest& frame) {
  if (!certified() || !frame.frameOfSequence || frame.compositing) return;
  if (frame.scene == m_scene) return;
  m_scene = frame.scene;
  m_sceneFrames = 0;
  m_doubleFrames = 0;
  m_halvesFirstFrames = 0;
}

// The precision, with fast fp64 (llvmpipe): double decides almost every ray but its root pass
// costs more than float's (half the lanes); float is cheaper where it decides nearly every ray,
// and far dearer where the CPU must redo a quarter of them. So a scene's first frame is double,
// the next float, and float stays while it redoes at most kFloatEnough of the rays; above,
// double for kDoubleFrames frames, then float is tried again (the view may have moved). A
// one-shot render (and a frame of several surfaces) is always double, so the same request gives
// the same image whatever came before it (a pinned root may shade a pixel one 8-bit step apart
// in the two precisions); where prefersFloat says (a deep view, a high degree), always float.
// The halves, below degree 13 in certified float: the whole window first, then the halves where
// it leaves a ray uncertain, as most rays are decided on the whole; but after a frame where more
// than kHalvesFirstShare of the rays needed the halves, the next kHalvesFirstFrames frames search
// the halves alone (then the whole is tried again): the halves alone pay where many rays need
// them and cost more where almost none do. A one-shot render searches the whole first.
void CertifiedFramePlan::beginFrame(const FrameRequest& frame) {
  m_frame = frame;
  enterScene(frame);
  m_frameDouble = !weighsPrecision(frame) || m_sceneFrames == 0 || m_doubleFrames > 0;
  m_frameHalvesFirst = adaptsHalves(frame) && m_halvesFirstFrames > 0;
}

bool CertifiedFramePlan::prefersFloat(int degree, bool deepView) const {
  return certified() && degree <= kLocalBoundsMaxDegree && (deepView || degree >= kFloatFromDegree);
}

void CertifiedFramePlan::endFrame(const FrameCounts& counts) {
  const FrameRequest& frame = m_frame;
  const double rays = static_cast<double>(counts.width) * counts.height;
  if (weighsPrecision(frame)) {
    ++m_sceneFrames;
    if (m_frameDouble) {
      if (m_doubleFrames > 0) --m_doubleFrames;
    } else {
      // Redone: on the CPU, and, searching the whole window first, on the GPU over the halves of
      // their band window (a second or third contraction and search each, which can make a float
      // frame dearer than a double one). Where the halves decide many rays the next frames search
      // them alone instead: those are not redone.
      const long long halves = adaptsHalves(frame) ? 0 : counts.halves;
      if (static_cast<double>(counts.repaired + halves) / rays > kFloatEnough) m_doubleFrames = kDoubleFrames;
    }
  }
  if (!adaptsHalves(frame)) return;
  if (m_frameHalvesFirst) {
    --m_halvesFirstFrames;
    return;
  }
  if (static_cast<double>(counts.halves) > kHalvesFirstShare * rays) m_halvesFirstFrames = kHalvesFirstFrames;
}

} // namespace sc
