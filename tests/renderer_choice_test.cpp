// --renderer auto's model (app/renderer_choice.h): on a software rasterizer, which renderer a
// request goes to. The figures it holds were measured on the CI machine; these tests pin the
// decisions they imply, which `surfcast render -v` reports and tests/cli_test.sh checks end to end.
#include "app/renderer_choice.h"

#include <gtest/gtest.h>

namespace sc::app {
namespace {

constexpr double kPixels512 = 512.0 * 512.0;

TEST(RendererChoice, TheGalleryDegreesGoToTheCpuOneShotOrTurning) {
  // Barth's sextic, Endraß's octic, Sarti's dodecic at 512x512: the CPU renderer draws them
  // before llvmpipe has its context and programs, and, from 2026-12-25's figures, turning too
  // (40 frames of Barth at 256x256: 0.35-0.50 s on the CPU, 0.61-0.68 s through llvmpipe; 36 of
  // Sarti at 512x512: 2.31 s against 2.97 s).
  for (int d = 1; d <= 24; ++d) {
    EXPECT_TRUE(estimateOnSoftwareGl(d, kPixels512, 1).cpuFaster()) << d;
    EXPECT_TRUE(estimateOnSoftwareGl(d, kPixels512, 36).cpuFaster()) << d;
  }
  // Small images at any degree: GL's start-up is most of their time.
  for (int d = 1; d <= 40; ++d) EXPECT_TRUE(estimateOnSoftwareGl(d, 16.0 * 16.0, 1).cpuFaster()) << d;
}

TEST(RendererChoice, HighDegreesGoToGl) {
  // From degree 32 the CPU renderer's rays need double-double and the formula's ray polynomial
  // (9.6 us a sample at 32, 21 at 40), where certified float through llvmpipe decides all but
  // 0.2% of them (3-5 us); at 28 the two are close and the one-shot goes to the CPU (512x512,
  // compact formula: 0.56 s on the CPU, 0.75-0.89 s through llvmpipe).
  EXPECT_TRUE(estimateOnSoftwareGl(28, kPixels512, 1).cpuFaster());
  for (int d : {32, 36, 40}) {
    EXPECT_FALSE(estimateOnSoftwareGl(d, kPixels512, 1).cpuFaster()) << d;
    EXPECT_FALSE(estimateOnSoftwareGl(d, 256.0 * 256.0, 1).cpuFaster()) << d;
  }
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
  EXPECT_EQ(describeAutoChoice(estimateOnSoftwareGl(36, kPixels512, 1)).rfind("gpu (auto:", 0), 0u);
}

} // namespace
} // namespace sc::app
