// --renderer auto's model (app/renderer_choice.h): on a software rasterizer, which renderer a
// request goes to. The figures it holds were measured on the CI machine; these tests pin the
// decisions they imply, which `surfcast render -v` reports and tests/cli_test.sh checks end to end.
#include "app/renderer_choice.h"

#include <gtest/gtest.h>

namespace sc::app {
namespace {

constexpr double kPixels512 = 512.0 * 512.0;

TEST(RendererChoice, OneShotRendersOfTheGalleryDegreesGoToTheCpu) {
  // Barth's sextic, Endraß's octic, Sarti's dodecic at 512x512: the CPU renderer draws them
  // before llvmpipe has its context and programs (bench/peers 512, 2026-12-17: processes of 82,
  // 116, 194 ms on the CPU; 0.20, 0.25, 0.31-0.33 s through llvmpipe).
  for (int d = 1; d <= 24; ++d) EXPECT_TRUE(estimateOnSoftwareGl(d, kPixels512, 1).cpuFaster()) << d;
  // Small images at any degree: GL's start-up is most of their time.
  for (int d = 1; d <= 40; ++d) EXPECT_TRUE(estimateOnSoftwareGl(d, 16.0 * 16.0, 1).cpuFaster()) << d;
}

TEST(RendererChoice, TurntablesAndDegree28GoToGl) {
  // Around degree 28 the CPU renderer's rays need the formula's ray polynomial more and more
  // (5400 ns a sample against 1560 at 24); from 32 the shaders mark so many that GL is slower.
  EXPECT_FALSE(estimateOnSoftwareGl(28, kPixels512, 1).cpuFaster());
  EXPECT_TRUE(estimateOnSoftwareGl(36, kPixels512, 1).cpuFaster());
  // A turntable's steady frames up to degree 12 are ~1.1-1.3x faster through llvmpipe on the
  // gallery (kGalleryCpu); from 14 the CPU renderer's are faster.
  EXPECT_FALSE(estimateOnSoftwareGl(6, kPixels512, 36).cpuFaster());
  EXPECT_FALSE(estimateOnSoftwareGl(12, kPixels512, 36).cpuFaster());
  EXPECT_TRUE(estimateOnSoftwareGl(16, kPixels512, 36).cpuFaster());
  EXPECT_FALSE(estimateOnSoftwareGl(2, 256.0 * 256.0, 100).cpuFaster());
}

TEST(RendererChoice, EstimatesGrowWithSizeFramesAndDegree) {
  const RendererEstimate small = estimateOnSoftwareGl(6, 256.0 * 256.0, 1);
  const RendererEstimate big = estimateOnSoftwareGl(6, kPixels512, 1);
  const RendererEstimate many = estimateOnSoftwareGl(6, kPixels512, 4);
  EXPECT_LT(small.cpuSeconds, big.cpuSeconds);
  EXPECT_LT(small.gpuSeconds, big.gpuSeconds);
  EXPECT_NEAR(many.cpuSeconds, 4.0 * big.cpuSeconds, 1e-12);
  EXPECT_LT(many.gpuSeconds, 4.0 * big.gpuSeconds); // the start-up is paid once
  for (int d = 2; d < 40; ++d) {
    EXPECT_LE(estimateOnSoftwareGl(d, kPixels512, 1).cpuSeconds, estimateOnSoftwareGl(d + 1, kPixels512, 1).cpuSeconds);
    EXPECT_LE(estimateOnSoftwareGl(d, kPixels512, 1).gpuSeconds, estimateOnSoftwareGl(d + 1, kPixels512, 1).gpuSeconds);
  }
}

TEST(RendererChoice, TheDescriptionNamesTheChoiceAndBothEstimates) {
  const std::string text = describeAutoChoice(estimateOnSoftwareGl(6, kPixels512, 1));
  EXPECT_EQ(text.rfind("cpu (auto: software GL only; estimated ", 0), 0u) << text;
  EXPECT_NE(text.find(" s on the CPU, "), std::string::npos) << text;
  EXPECT_EQ(describeAutoChoice(estimateOnSoftwareGl(28, kPixels512, 1)).rfind("gpu (auto:", 0), 0u);
}

} // namespace
} // namespace sc::app
