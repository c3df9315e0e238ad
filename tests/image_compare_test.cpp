// The image comparison behind surfcast diff and the reference-image tests.
#include "core/image_compare.h"

#include <gtest/gtest.h>

namespace sc {
namespace {

TEST(ImageCompare, ThresholdsAsIdiff) {
  Image a(10, 10), b(10, 10);
  EXPECT_TRUE(compareImages(a, b, {}).passed);
  b.at(3, 4)[1] = 0.5f; // one pixel of 100 off by 0.5
  const CompareResult r = compareImages(a, b, {0.1, 0.0});
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failing, 1);
  EXPECT_DOUBLE_EQ(r.failingPercent, 1.0);
  EXPECT_DOUBLE_EQ(r.maxDifference, 0.5);
  EXPECT_EQ(r.worstX, 3);
  EXPECT_EQ(r.worstY, 4);
  EXPECT_TRUE(compareImages(a, b, {0.1, 1.0}).passed); // 1% allowed
  EXPECT_TRUE(compareImages(a, b, {0.5, 0.0}).passed); // under the threshold
  EXPECT_FALSE(compareImages(a, Image(10, 11), {1.0, 100.0}).passed);
  EXPECT_FLOAT_EQ(differenceImage(a, b, 2.0f).at(3, 4)[1], 1.0f);
}

TEST(ImageCompare, HardFailCapsTheLargestDifference) {
  Image a(10, 10), b(10, 10);
  b.at(7, 1)[0] = 0.25f;
  EXPECT_TRUE(compareImages(a, b, {0.1, 1.0}).passed);       // 1% allowed, no cap
  EXPECT_FALSE(compareImages(a, b, {0.1, 1.0, 0.2}).passed); // but 0.25 > the cap 0.2
  EXPECT_TRUE(compareImages(a, b, {0.1, 1.0, 0.25}).passed); // the cap itself is allowed
}

} // namespace
} // namespace sc
