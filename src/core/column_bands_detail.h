// What core/column_bands.cpp (the job's set-up) and core/band_columns.cpp (each column's bands)
// share: the bands of rows with their G restricted in v, and one computeColumnBands job.
// Internal to those two files.
#pragma once

#include "core/column_bands.h"
#include "core/frustum_form.h"

#include <atomic>
#include <vector>

namespace sc::column_detail {

// The lanes of the banded columns' w restrictions: index j, padded to a multiple of 4 with
// zeros, so that every row update runs over whole AVX2 vectors (at degree 12, 13 lanes left a
// scalar remainder a row; kernels of a constant lane count took little more off, not worth their
// dispatch). The padding lanes stay 0 and are never read out.
inline int laneStride(int n) { return (n + 3) & ~3; }

struct Band {
  int first = 0, last = 0; // image rows
  double v0 = 0.0, v1 = 1.0; // the exact interval of the restriction
  double split = 0.0;        // the v0 restrictBernstein was given (its a)
  std::vector<double> g;     // G restricted in v, laid out (i (d+1) + k) L + j, L = laneStride
  DoubleDoubles gExtended;   // the same from G in double-double (deep bands), or empty
};

struct Columns {
  int degree, width;
  BandDepthSearch search;
  const std::vector<double>& g;
  std::vector<double> absG;
  const std::vector<Band>& bands;
  PixelBasis m;
  std::vector<Interval> windows; // band b's window of column p at b width + p (bandWindows)
  const std::vector<float>& clip; // every pixel's clip interval (computeClipIntervals)
  ColumnBands& out;
  std::atomic<int>& deepBands;
};

// Every band of the columns this thread takes from `next`, kColumnsPerTake at a time, until
// none are left: 2 (d+1)^3 multiply-adds a column and band, 2 (d+1)^3 more a column, and each
// window's restriction in w, (d+1) d² lerps. Why taken, not shared out in halves: zoomed in, a
// column's deep bands cost ~10x a default band's, and where they lie is the view's.
inline constexpr int kColumnsPerTake = 4;
void bandsOfColumns(const Columns& job, std::atomic<int>& next);

} // namespace sc::column_detail
