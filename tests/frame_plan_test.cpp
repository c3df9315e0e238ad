// The GPU renderer's per-frame choices without GL (render/certified_frame_plan.h): the precision
// a frame is certified in, the bound per coefficient, the halves alone, and what moves them.
#include "render/certified_frame_plan.h"

#include <gtest/gtest.h>

#include <string>

namespace sc {
namespace {

FrameRequest sequenceFrame(int degree, double probe = 1.0) {
  FrameRequest f;
  f.frameOfSequence = true;
  f.degree = degree;
  f.scene = {probe, 2.0, degree, 64, 64, 1};
  return f;
}

FrameCounts counts(long long repaired, long long halves = 0) { return {repaired, halves, 64, 64}; }

constexpr long long kRays = 64 * 64;

TEST(FramePlan, OneShotRendersAreDoubleWhereFp64IsFastElseFloat) {
  CertifiedFramePlan fast(GpuPrecision::Auto, true), slow(GpuPrecision::Auto, false);
  FrameRequest oneShot;
  oneShot.degree = 6;
  for (int i = 0; i < 3; ++i) {
    fast.beginFrame(oneShot);
    slow.beginFrame(oneShot);
    EXPECT_TRUE(fast.usesDouble());
    EXPECT_FALSE(slow.usesDouble());
    fast.endFrame(counts(0));
    slow.endFrame(counts(0));
  }
  EXPECT_TRUE(fast.certified());
  EXPECT_FALSE(fast.localBounds(6)) << "no bound per coefficient in double";
  EXPECT_TRUE(slow.localBounds(6));
}

TEST(FramePlan, PlainPrecisionsAreWhatTheySay) {
  CertifiedFramePlan f(GpuPrecision::Float, true), d(GpuPrecision::Double, false);
  f.beginFrame(sequenceFrame(6));
  d.beginFrame(sequenceFrame(6));
  EXPECT_FALSE(f.usesDouble());
  EXPECT_TRUE(d.usesDouble());
  EXPECT_FALSE(f.certified());
  EXPECT_FALSE(f.prefersFloat(6, true));
}

// With fast fp64: a scene's first frame in double, then float while float redoes at most 10% of
// the rays; above, 32 frames of double, then float again. A new scene starts afresh.
TEST(FramePlan, FloatStaysWhileItDecidesAndDoubleTakesOverForAWhile) {
  CertifiedFramePlan plan(GpuPrecision::Auto, true);
  const FrameRequest frame = sequenceFrame(6);
  std::string precisions;
  const auto run = [&](long long repaired) {
    plan.beginFrame(frame);
    precisions += plan.usesDouble() ? 'd' : 'f';
    plan.endFrame(counts(repaired));
  };
  run(0);
  run(kRays / 20); // 5%: float stays
  run(kRays / 20);
  run(kRays / 5); // 20%: double from the next frame on
  for (int i = 0; i < 32; ++i) run(0);
  run(0);
  EXPECT_EQ(precisions, "dfff" + std::string(32, 'd') + "f");
  // A new scene: its first frame in double again.
  const FrameRequest other = sequenceFrame(6, 7.0);
  plan.beginFrame(other);
  EXPECT_TRUE(plan.usesDouble());
  plan.endFrame(counts(0));
  plan.beginFrame(other);
  EXPECT_FALSE(plan.usesDouble());
}

// From degree 13 a float frame searches the halves alone: no ray gets a depth of its own on
// them, so none is counted, and float stays while the CPU redoes few rays.
TEST(FramePlan, FromDegree13TheHalvesAloneInFloatFrames) {
  CertifiedFramePlan plan(GpuPrecision::Auto, true);
  const FrameRequest frame = sequenceFrame(20);
  plan.beginFrame(frame);
  EXPECT_TRUE(plan.usesDouble());
  plan.endFrame(counts(0));
  for (int i = 0; i < 3; ++i) {
    plan.beginFrame(frame);
    EXPECT_FALSE(plan.usesDouble());
    EXPECT_TRUE(plan.halvesFirst(20));
    EXPECT_FALSE(plan.countsHalves());
    plan.endFrame(counts(kRays / 20));
  }
}

// Below degree 13 in float: the whole window first; after a frame where more than 2% of the
// rays needed the halves, 32 frames of the halves alone, then the whole again.
TEST(FramePlan, HalvesAloneAfterAFrameThatNeededThem) {
  CertifiedFramePlan plan(GpuPrecision::Auto, false);
  const FrameRequest frame = sequenceFrame(8);
  std::string choices;
  const auto run = [&](long long halves) {
    plan.beginFrame(frame);
    choices += plan.halvesFirst(8) ? 'h' : 'w';
    EXPECT_EQ(plan.countsHalves(), !plan.halvesFirst(8));
    plan.endFrame(counts(0, halves));
  };
  run(kRays / 100); // 1%: the whole stays first
  run(kRays / 10);  // 10%: the halves alone from the next frame
  for (int i = 0; i < 32; ++i) run(0);
  run(0);
  EXPECT_EQ(choices, "ww" + std::string(32, 'h') + "w");
  EXPECT_TRUE(plan.halvesFirst(13)) << "from degree 13 always";
  FrameRequest oneShot;
  oneShot.degree = 8;
  plan.beginFrame(oneShot);
  EXPECT_FALSE(plan.halvesFirst(8)) << "a one-shot render searches the whole first";
}

TEST(FramePlan, BoundsPerCoefficientAtEveryDegreeAndDeepViewsInFloat) {
  CertifiedFramePlan plan(GpuPrecision::Auto, true);
  plan.beginFrame(FrameRequest{}); // a one-shot frame: double
  ASSERT_TRUE(plan.usesDouble());
  EXPECT_TRUE(plan.prefersFloat(12, true));
  EXPECT_FALSE(plan.prefersFloat(12, false));
  EXPECT_TRUE(plan.prefersFloat(40, true)) << "deep bands at every degree: a bound per coefficient in float";
  // High degrees, not zoomed: float from 26, where one bound for all in double stops deciding.
  EXPECT_FALSE(plan.prefersFloat(CertifiedFramePlan::kFloatFromDegree - 1, false));
  EXPECT_TRUE(plan.prefersFloat(CertifiedFramePlan::kFloatFromDegree, false));
  EXPECT_TRUE(plan.prefersFloat(40, false));
  plan.preferFloat();
  EXPECT_FALSE(plan.usesDouble());
  EXPECT_TRUE(plan.localBounds(40));
}

TEST(FramePlan, SeveralSurfacesAreDoubleWithFastFp64AndNeverAdapt) {
  CertifiedFramePlan plan(GpuPrecision::Auto, true);
  FrameRequest frame = sequenceFrame(6);
  frame.compositing = true;
  for (int i = 0; i < 3; ++i) {
    plan.beginFrame(frame);
    EXPECT_TRUE(plan.usesDouble());
    EXPECT_FALSE(plan.countsHalves());
    plan.endFrame(counts(kRays));
  }
}

} // namespace
} // namespace sc
