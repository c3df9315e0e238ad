// --renderer auto's model (app/renderer_choice.h): on a software rasterizer, which renderer a
// request goes to. The figures it holds were measured on the CI machine; these tests pin the
// decisions they imply, which `surfcast render -v` reports and tests/cli_test.sh checks end to end.
#include "app/renderer_choice.h"

#include <gtest/gtest.h>

namespace sc::app {
namespace {

constexpr double kPixels512 = 512.0 * 512.0;

TEST(RendererChoice, OneShotRendersOfTheGalleryDegreesGoToTheCpu) {
  // Barth's sextic, Endraß's octic at 512x512: the CPU renderer draws them before llvmpipe has
  // its context and programs (0.16 s and 0.25 s against 0.22-0.34 s and 0.29-0.31 s measured).
  EXPECT_TRUE(estimateOnSoftwareGl(6, kPixels512, 1).cpuFaster());
  EXPECT_TRUE(estimateOnSoftwareGl(8, kPixels512, 1).cpuFaster());
  // Small images at any degree: GL's start-up is most of their time.
  for (int d = 1; d <= 40; ++d) EXPECT_TRUE(estimateOnSoftwareGl(d, 16.0 * 16.0, 1).cpuFaster()) << d;
}

TEST(RendererChoice, SartiAndHighDegreesAndTurntablesGoToGl) {
  // Sarti's dodecic at 512x512: 0.38-0.49 s through llvmpipe against 0.49-0.61 s on the CPU.
  EXPECT_FALSE(estimateOnSoftwareGl(12, kPixels512, 1).cpuFaster());
  for (int d = 12; d <= 40; ++d) EXPECT_FALSE(estimateOnSoftwareGl(d, kPixels512, 1).cpuFaster()) << d;
  // A turntable's steady frames are ~1.6x faster through llvmpipe.
  EXPECT_FALSE(estimateOnSoftwareGl(6, kPixels512, 36).cpuFaster());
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
  EXPECT_EQ(describeAutoChoice(estimateOnSoftwareGl(30, kPixels512, 1)).rfind("gpu (auto:", 0), 0u);
}

} // namespace
} // namespace sc::app
