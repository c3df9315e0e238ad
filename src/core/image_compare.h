// Comparing two images, with idiff's vocabulary (OpenImageIO's idiff: -fail, -failpercent),
// so that a failure can be reproduced by hand: idiff -fail F -failpercent P A B.
//
// A pixel fails when any channel differs by more than `fail`; the comparison passes when at
// most `failPercent` percent of the pixels fail (and the sizes agree).
#pragma once

#include "core/image.h"

namespace sc {

struct CompareOptions {
  double fail = 0.0;        // largest channel difference a pixel may have without failing
  double failPercent = 0.0; // percentage of pixels allowed to fail
  double hardFail = 1.0;    // a single pixel differing by more than this fails (idiff -hardfail); 1: no cap
};

struct CompareResult {
  bool sizesMatch = false;
  double maxDifference = 0.0; // largest channel difference anywhere
  int worstX = 0, worstY = 0; // where it is
  double meanDifference = 0.0;
  long long failing = 0; // pixels over `fail`
  double failingPercent = 0.0;
  bool passed = false;
};

CompareResult compareImages(const Image& a, const Image& b, const CompareOptions& options);

// |a - b| per channel, scaled by `gain` (so small errors are visible), alpha set to 1.
Image differenceImage(const Image& a, const Image& b, float gain = 8.0f);

} // namespace sc
