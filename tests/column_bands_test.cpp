// The banded columns of the certified float path (core/column_bands.h): restricted in v to
// the band and in w to the window on the CPU in double, then contracted in float as root.frag
// does, every ray's coefficients stay within E_k = (d + 4) u A_k + (15 d + 3) 2^-53 S of the
// exact ones, and the windows hold every ray's clip interval (from the CPU, rounded to float).
#include "core/bernstein.h"
#include "core/column_bands.h"
#include "core/deep_bands.h"
#include "core/float_float.h"
#include "core/frustum_form.h"
#include "core/scene.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

namespace sc {
namespace {

using Long = long double; // 64-bit significand: its own error is far below the bound's terms

// Restricts Bernstein coefficients c to [a, b] in long double (left part at b, then the right
// part of that at a / b, the same split points restrictBernstein takes).
void restrictExactly(std::vector<Long>& c, double a, double b) {
  const int d = static_cast<int>(c.size()) - 1;
  if (b < 1.0)
    for (int r = 1; r <= d; ++r)
      for (int k = d; k >= r; --k) c[static_cast<std::size_t>(k)] = (1 - Long(b)) * c[k - 1] + Long(b) * c[k];
  if (!(a > 0.0)) return;
  const Long t = a / b; // restrictBernstein's t: fl(a / b)
  for (int r = 1; r <= d; ++r)
    for (int k = 0; k <= d - r; ++k) c[static_cast<std::size_t>(k)] = (1 - t) * c[k] + t * c[k + 1];
}

// The Bernstein polynomial c on [0, 1] at t (long double de Casteljau).
Long valueAt(std::vector<Long> c, double t) {
  for (std::size_t r = 1; r < c.size(); ++r)
    for (std::size_t k = 0; k + r < c.size(); ++k) c[k] = (1 - Long(t)) * c[k] + Long(t) * c[k + 1];
  return c[0];
}

// Whether the Bernstein polynomial c on [0, 1] changes sign at 257 points of [a, b] (long
// double de Casteljau): the deep bands' dropped pieces must show none.
bool changesSign(const std::vector<Long>& c, double a, double b) {
  int first = 0;
  for (int s = 0; s <= 256; ++s) {
    std::vector<Long> x = c;
    const Long t = a + (b - a) * (s / 256.0L);
    for (std::size_t r = 1; r < x.size(); ++r)
      for (std::size_t k = 0; k + r < x.size(); ++k) x[k] = (1 - t) * x[k] + t * x[k + 1];
    const int sign = x[0] > 0 ? 1 : x[0] < 0 ? -1 : 0;
    if (sign != 0 && first != 0 && sign != first) return true;
    if (first == 0) first = sign;
  }
  return false;
}

TEST(ColumnBands, FloatContractionOfTheBandsStaysWithinTheBound) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0), exponent(-6.0, 6.0);
  constexpr int kSize = 12, kBands = 3;
  const Scene scene = compactTestScene(4);
  const FrustumMap map(scene.effectiveCamera(), scene.clip, 1.0);
  double worst = 0.0, worstNormal = 0.0;
  long long checked = 0, dropped = 0, skipped = 0, checkedNormal = 0, crossing = 0, endless = 0;
  for (int trial = 0; trial < 2 * 22; ++trial) {
    const int d = std::min(40, trial / 2 < 12 ? trial / 2 + 1 : 12 + 3 * (trial / 2 - 11));
    const int n = d + 1;
    std::vector<double> g(static_cast<std::size_t>(n) * n * n);
    for (double& v : g) v = (unit(rng) - 0.5) * std::pow(10.0, exponent(rng));
    // Every other form 1e-9 of that plus 1e3 (u − u_5), which vanishes on column 5: there T
    // cancels in double, float sees only what is left, and the bound's S term covers the rest.
    // In the deep trials the other form is 1e3 times a form constant in v (or u) plus 1e-9 of
    // that: T^v (or T', the deep bands' ∂g/∂v and ∂g/∂u) is 1e-12 of T, and the terms of their
    // bounds for T's double arithmetic count.
    if (trial % 4 == 1)
      for (int i = 0; i < n; ++i)
        for (int jk = 0; jk < n * n; ++jk) {
          double& v = g[static_cast<std::size_t>(i * n * n + jk)];
          v = 1e-9 * v + 1e3 * (double(i) / d - 5.5 / kSize);
        }
    if (trial % 4 == 3)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            const int other = trial % 8 == 3 ? i : j; // the index the large part keeps
            double& v = g[static_cast<std::size_t>((i * n + j) * n + k)];
            v = 1e-9 * v + 1e3 * (1.0 + std::sin(1.7 * other + 0.9 * k));
          }
    std::vector<float> clips;
    computeClipIntervals(map, kSize, kSize, clips);
    ColumnBands bands;
    // In trials 1 and 6 of every 8 (a cancelling form, and a deep band) G carries an error of up
    // to ρ (1e-9, or 1e-4 below) of each entry, as the CPU stage's G does (FrustumForm::stageError): the bands
    // are computed from that G and ρ, the exact rays below from the G without it, and only the
    // bound's ρ S covers the difference (the double arithmetic's share is 1e-14 S).
    // Trials 5 and 6 (a cancelling form whose halves come from G in double-double from
    // kHalvesInDoubleDoubleFrom, and a deep band from G in double-double) with ρ = 1e-4 of one
    // sign, above float's rounding, so that the ρ S term is what the check meets.
    const bool worstRho = trial % 8 == 5 || trial % 8 == 6;
    const bool perturbed = trial % 8 == 1 || worstRho;
    const double rho = perturbed ? (worstRho ? 1e-4 : 1e-9) : 0.0;
    std::vector<double> given = g;
    double largest = 0.0;
    for (double& v : given) {
      largest = std::max(largest, std::fabs(v));
      // Trials 5 and 6 of 8 with the worst error, ρ |g| of one sign everywhere: there the ρ S
      // term alone must cover it, and half of it does not.
      if (perturbed) v += rho * std::fabs(v) * (worstRho ? 1.0 : 2.0 * unit(rng) - 1.0);
    }
    // Every fourth trial as a deep band (BandDepthSearch): pieces of 2^-20 of the window, so
    // that the halves are the first run of the search's pieces, restricted by two more splits.
    // Every other deep trial from G in double-double too (FrustumForm::extendedCoefficients): the
    // run searched again in double-double where the double one is full, the windows' T and T'
    // by the chain of splits in double-double (band_columns.cpp, deepPartsExtended). The other
    // trials have it too: there from kHalvesInDoubleDoubleFrom the halves come from it
    // (halvesExtended), below it it is not read.
    const std::vector<DoubleDouble> extended(given.begin(), given.end());
    const bool deepTrial = trial % 4 >= 2;
    const BandDepthSearch search{rho, deepTrial ? 0x1p-20 : 0.0, largest,
                                 !deepTrial || trial % 8 >= 6 ? &extended : nullptr};
    computeColumnBands(given, d, clips, kSize, kSize, kBands, 2, bands, search);
    ASSERT_EQ(bands.bands, kBands);
    const PixelBasis m = makePixelBasis(kSize, d);
    const BoundUnits units = bandBoundUnits(d, kFloatUnit, rho); // the GPU's uBoundUnit
    const double x = units.contraction, y = units.stage;
    for (int q = 0; q < kSize; ++q)
      for (int p = 0; p < kSize; ++p) {
        const int b = q / bands.bandRows;
        // The band's window as computeColumnBands takes it: the union of its rows' clip intervals.
        const int first = b * bands.bandRows, last = std::min(kSize, first + bands.bandRows) - 1;
        float lo = 2.0f, hi = -1.0f;
        for (int r = first; r <= last; ++r) {
          const float* cr = clips.data() + 2 * (static_cast<std::size_t>(r) * kSize + p);
          if (!(cr[0] < cr[1])) continue;
          lo = std::min(lo, cr[0]);
          hi = std::max(hi, cr[1]);
        }
        const int windows = bands.windowsPerBand;
        const auto texel = [&](int i) { return bands.window.data() + 4 * ((static_cast<std::size_t>(b) * windows + i) * kSize + p); };
        // A deep band: windows 1, 2, .., 0 in that order (the run from A >= w0, then the windows
        // past it) tile [A, w1], each starting where the one before it ends (empty ones left
        // out); its texels' w > 0. Or they end early, at a window where every ray of the band
        // crosses for certain (crossesInTheWindow) or past which none has a root (checked on the
        // exact ray below).
        const bool deepBand = texel(0)[3] > 0.0f;
        std::vector<float> expectedStart(static_cast<std::size_t>(windows), 0.0f);
        int endsIn = -1; // the window the band's windows end at, short of w1
        float endsAt = hi;
        if (deepBand) {
          float end = texel(1)[0];
          int lastUsed = -1;
          for (int step = 1; step <= windows; ++step) {
            const int i = step == windows ? 0 : step;
            expectedStart[static_cast<std::size_t>(i)] = end;
            if (texel(i)[0] < texel(i)[1]) {
              end = texel(i)[1];
              lastUsed = i;
            }
          }
          if (end != hi && texel(1)[0] < texel(1)[1]) {
            ASSERT_LT(end, hi);
            endsIn = lastUsed;
            endsAt = end;
          } else {
            ASSERT_EQ(end, hi);
          }
        }
        for (int i = 0; i < windows; ++i) { // the band's whole window, then its halves
          const std::size_t c = (static_cast<std::size_t>(b) * windows + i) * kSize + p;
          const float w0 = bands.window[4 * c], w1 = bands.window[4 * c + 1];
          const float middle = texel(2)[0];
          ASSERT_EQ(bands.window[4 * c + 3] > 0.0f, deepBand);
          if (deepBand) {
            if (!(w0 < w1)) continue; // a window past the run too short for a float
            if (i == 1)
              ASSERT_GE(w0, lo);
            else
              ASSERT_EQ(w0, expectedStart[static_cast<std::size_t>(i)]);
          } else if (i > 0) {
            if (!(w0 < w1)) continue; // an empty half, or a deep layout's window past the halves
            ASSERT_LT(i, kBandWindows);
            // Too narrow to halve: window 1 is the whole (AWindowTooNarrowToHalveIsItsOwnLeftHalf).
            if (!bandHalves({lo, hi}).split) continue;
            ASSERT_EQ(i == 1 ? w0 : w1, i == 1 ? lo : hi);
            ASSERT_EQ(i == 1 ? w1 : w0, middle);
          }
          const Interval clip = map.clipInterval((p + 0.5) / kSize, (q + 0.5) / kSize);
          const float* clipF = clips.data() + 2 * (static_cast<std::size_t>(q) * kSize + p);
          if (clip.empty()) {
            ASSERT_FALSE(clipF[0] < clipF[1]);
            continue;
          }
          ASSERT_EQ(clipF[0], static_cast<float>(clip.lo));
          ASSERT_EQ(clipF[1], static_cast<float>(clip.hi));
          // The exact ray the band describes: at v* = v0 + local (v1 − v0) for the local parameter
          // the basis was computed at (within an ulp of v_q), restricted to the window.
          const double v1 = static_cast<double>(last + 1) / kSize, t = static_cast<double>(first) / kSize / v1;
          const Long v0 = Long(t) * v1;
          const double local =
              static_cast<double>(((q + 0.5) / kSize - static_cast<double>(v0)) / (v1 - static_cast<double>(v0)));
          const Long vStar = v0 + Long(local) * (v1 - v0);
          std::vector<Long> nv(static_cast<std::size_t>(n)), exact(static_cast<std::size_t>(n), 0);
          bernsteinBasis<Long>(d, vStar, nv.data());
          for (int l = 0; l < n; ++l)
            for (int j = 0; j < n; ++j)
              for (int k = 0; k < n; ++k)
                exact[static_cast<std::size_t>(k)] += Long(m.row(p)[l]) * nv[static_cast<std::size_t>(j)] *
                                                      g[static_cast<std::size_t>((l * n + j) * n + k)];
          // The window the band's windows end at, short of w1: the ray's clip interval holds it
          // and the exact ray has opposite signs at its ends (a root in it, whatever float says),
          // or the exact ray has no root past it.
          if (i == endsIn) {
            const Long at0 = valueAt(exact, w0), at1 = valueAt(exact, w1);
            const bool crosses = clipF[0] <= w0 && w1 <= clipF[1] && ((at0 > 0 && at1 < 0) || (at0 < 0 && at1 > 0));
            const bool nonePast = endsAt >= clipF[1] || !changesSign(exact, endsAt, clipF[1]);
            ASSERT_TRUE(crosses || nonePast) << "p " << p << " q " << q << " window " << i;
            ++(crosses ? crossing : endless);
          }
          // A deep band's normals: ∂g/∂u (M') and ∂g/∂v (the global v's basis' derivative at v*).
          const bool deep = bands.window[4 * c + 3] > 0.0f;
          std::vector<Long> exactU(static_cast<std::size_t>(n), 0), exactV(exactU), dv(exactU);
          bernsteinDerivativeBasis<Long>(d, vStar, dv.data());
          for (int l = 0; deep && l < n; ++l)
            for (int j = 0; j < n; ++j)
              for (int k = 0; k < n; ++k) {
                const Long gl = g[static_cast<std::size_t>((l * n + j) * n + k)];
                exactU[static_cast<std::size_t>(k)] += Long(m.derivativeRow(p)[l]) * nv[static_cast<std::size_t>(j)] * gl;
                exactV[static_cast<std::size_t>(k)] += Long(m.row(p)[l]) * dv[static_cast<std::size_t>(j)] * gl;
              }
          // A deep band whose every piece was dropped has empty windows: its rays have no root.
          // Else window 0 holds the ray's clip interval (not in a deep band), and a deep band's
          // left half starts past no root of it.
          if (i == 0 && !deepBand && !(w0 < w1)) {
            ASSERT_GT(search.leafWidth, 0.0) << "p " << p << " q " << q;
            ASSERT_FALSE(changesSign(exact, clipF[0], clipF[1])) << "p " << p << " q " << q;
            ++dropped;
            continue;
          }
          if (i == 0 && !deepBand) {
            ASSERT_EQ(w0, lo) << "p " << p << " q " << q;
            ASSERT_EQ(w1, hi) << "p " << p << " q " << q;
            ASSERT_LE(w0, clipF[0]) << "p " << p << " q " << q;
            ASSERT_GE(w1, clipF[1]) << "p " << p << " q " << q;
          }
          if (deepBand && i == 1 && w0 > clipF[0]) {
            ASSERT_FALSE(changesSign(exact, clipF[0], std::min<double>(w0, clipF[1]))) << "p " << p << " q " << q;
            ++skipped;
          }
          // The whole window by two splits; a half by one more, of that, at bandHalves' point;
          // a deep band's windows by two more, to their share [from, to] of the whole.
          for (std::vector<Long>* r : {&exact, &exactU, &exactV}) restrictExactly(*r, lo, hi);
          if (i > 0 || deepBand) {
            const BandHalves halves = bandHalves({lo, hi});
            const double from = (w0 - double(lo)) / (double(hi) - lo), to = (w1 - double(lo)) / (double(hi) - lo);
            if (!deepBand) { ASSERT_EQ(i == 1 ? to : from, halves.at); } // the middle split
            for (std::vector<Long>* r : {&exact, &exactU, &exactV}) restrictExactly(*r, from, to);
          }
          // root.frag's deepNormalCertain: T' and T^v with the band's N, in float, within
          // x A_k + e' and x A_k + e^v.
          for (int which = 0; deep && which < 2; ++which) {
            const std::vector<float>& from = which == 0 ? bands.tPrimeBands : bands.tVBands;
            const std::vector<Long>& want = which == 0 ? exactU : exactV;
            const double e = bands.window[4 * c + 2 + which];
            std::vector<float> cd(static_cast<std::size_t>(n), 0.0f), ad(cd);
            for (int j = 0; j < n; ++j) {
              const float nb = bands.basis[(static_cast<std::size_t>(q) * n + j) * 4];
              for (int k = 0; k < n; ++k) {
                const float tv = from[(c * n + j) * bands.texelsPerRow * 4 + k];
                cd[static_cast<std::size_t>(k)] += nb * tv;
                ad[static_cast<std::size_t>(k)] += nb * std::fabs(tv);
              }
            }
            for (int k = 0; k < n; ++k) {
              const double err = static_cast<double>(std::fabs(Long(cd[k]) - want[static_cast<std::size_t>(k)]));
              const double bound = x * ad[static_cast<std::size_t>(k)] + e;
              worstNormal = std::max(worstNormal, err / bound);
              ++checkedNormal;
              ASSERT_LE(err, bound) << (which == 0 ? "T' " : "T^v ") << "degree " << d << " p " << p << " q " << q
                                    << " k " << k << " window " << i;
            }
          }
          // root.frag's contractCertified, in float.
          std::vector<float> cf(static_cast<std::size_t>(n), 0.0f), a(cf);
          float s = 0.0f;
          for (int j = 0; j < n; ++j) {
            const float nb = bands.basis[(static_cast<std::size_t>(q) * n + j) * 4];
            s += nb * bands.scale[c * bands.texelsPerRow * 4 + j];
            for (int k = 0; k < n; ++k) {
              const float tv = bands.t[(c * n + j) * bands.texelsPerRow * 4 + k];
              cf[static_cast<std::size_t>(k)] += nb * tv;
              a[static_cast<std::size_t>(k)] += nb * std::fabs(tv);
            }
          }
          for (int k = 0; k < n; ++k) {
            const double err = static_cast<double>(std::fabs(Long(cf[k]) - exact[static_cast<std::size_t>(k)]));
            const double bound = x * a[static_cast<std::size_t>(k)] + y * s;
            worst = std::max(worst, err / bound);
            ++checked;
            ASSERT_LE(err, bound) << "degree " << d << " p " << p << " q " << q << " k " << k << " window " << i;
          }
        }
      }
  }
  std::printf("%lld coefficients, worst error %.3f of the bound; deep bands: %lld rays dropped, %lld started past "
              "their clip interval's start, %lld crossing in the window their band's windows end at and %lld "
              "with no root past it, %lld coefficients of T' and T^v, worst %.3f of their bounds\n",
              checked, worst, dropped, skipped, crossing, endless, checkedNormal, worstNormal);
  EXPECT_GT(checked, 1000);
  EXPECT_GT(checkedNormal, 1000);
  EXPECT_GT(dropped + skipped, 10); // the deep bands' search ran
  EXPECT_GT(crossing, 0);            // and some band's windows ended where its rays cross
  EXPECT_GT(endless, 0);             // or with none past them
}

// The CPU renderer's rays take their clip intervals a row at a time (clipIntervalsOfRow, over
// SIMD lanes for a sphere): the same doubles as FrustumMap::clipInterval, pixel by pixel, for
// both projections and every clip shape, with the sphere's silhouette inside the image.
TEST(ColumnBands, ARowsClipIntervalsAreThePixelsOwnBitForBit) {
  constexpr int kWidth = 61, kHeight = 37;
  int hits = 0, misses = 0;
  for (const Projection projection : {Projection::Perspective, Projection::Orthographic})
    for (const ClipShape shape : {ClipShape::Sphere, ClipShape::Box, ClipShape::None}) {
      Camera camera;
      camera.projection = projection;
      camera.eye = {1.3, -0.7, 3.1};
      camera.target = {0.1, 0.2, -0.3};
      camera.orthoHeight = 3.0;
      ClipVolume clip;
      clip.shape = shape;
      clip.center = {0.2, -0.1, 0.05};
      clip.radius = 0.9;
      clip.halfExtent = {0.8, 0.6, 0.7};
      const FrustumMap map(camera, clip, double(kWidth) / kHeight);
      std::vector<Interval> row(kWidth);
      for (int q = 0; q < kHeight; ++q) {
        clipIntervalsOfRow(map, kWidth, kHeight, q, row.data());
        for (int p = 0; p < kWidth; ++p) {
          const Interval want = map.clipInterval((p + 0.5) / kWidth, (q + 0.5) / kHeight);
          const Interval& got = row[static_cast<std::size_t>(p)];
          ASSERT_EQ(got.empty(), want.empty()) << "p " << p << " q " << q;
          if (want.empty()) {
            ++misses;
            continue;
          }
          ++hits;
          ASSERT_EQ(got.lo, want.lo) << "p " << p << " q " << q;
          ASSERT_EQ(got.hi, want.hi) << "p " << p << " q " << q;
        }
      }
    }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 100); // the sphere's and the box's outside
}

// A band window too narrow to halve at a float (one ulp wide) is its own left half, with its T,
// and has no right half: root.frag from degree 13 searches the halves alone (HALVES_FIRST), and
// an empty left half would have dropped such a band's rays as misses, for certain.
TEST(ColumnBands, AWindowTooNarrowToHalveIsItsOwnLeftHalf) {
  constexpr int d = 3, n = d + 1, kSize = 8;
  std::vector<double> g(static_cast<std::size_t>(n) * n * n);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = std::sin(1.0 + static_cast<double>(i));
  const float lo = 0.5f, hi = std::nextafter(lo, 1.0f);
  ASSERT_FALSE(bandHalves({lo, hi}).split);
  std::vector<float> clips;
  for (int r = 0; r < kSize * kSize; ++r) clips.insert(clips.end(), {lo, hi});
  ColumnBands bands;
  computeColumnBands(g, d, clips, kSize, kSize, 1, 1, bands);
  const std::size_t texels = static_cast<std::size_t>(n) * bands.texelsPerRow * 4;
  const std::size_t scales = static_cast<std::size_t>(bands.texelsPerRow) * 4;
  for (int p = 0; p < kSize; ++p) {
    const std::size_t whole = static_cast<std::size_t>(p), left = whole + kSize, right = left + kSize;
    EXPECT_EQ(bands.window[4 * whole], lo);
    EXPECT_EQ(bands.window[4 * whole + 1], hi);
    EXPECT_EQ(bands.window[4 * left], lo) << p;
    EXPECT_EQ(bands.window[4 * left + 1], hi) << p;
    EXPECT_FALSE(bands.window[4 * right] < bands.window[4 * right + 1]) << p;
    int nonzero = 0;
    for (std::size_t k = 0; k < texels; ++k) {
      EXPECT_EQ(bands.t[left * texels + k], bands.t[whole * texels + k]) << p << " " << k;
      nonzero += bands.t[whole * texels + k] != 0.0f ? 1 : 0;
    }
    EXPECT_GT(nonzero, 0) << p;
    for (std::size_t k = 0; k < scales; ++k)
      EXPECT_EQ(bands.scale[left * scales + k], bands.scale[whole * scales + k]) << p << " " << k;
  }
}

// Where a row of T leaves padding in its last texel, its first float is the row's scale m^b_j,
// which root.frag's contraction sums as S (SCALE_IN_T); the rest of the padding stays zero.
TEST(ColumnBands, ARowsPaddingCarriesItsScale) {
  EXPECT_FALSE(scaleInPadding(7)); // 8 coefficients fill two texels
  EXPECT_FALSE(scaleInPadding(11));
  EXPECT_TRUE(scaleInPadding(12));
  constexpr int d = 5, n = d + 1, kSize = 8;
  ASSERT_TRUE(scaleInPadding(d));
  std::vector<double> g(static_cast<std::size_t>(n) * n * n);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = std::sin(2.0 + static_cast<double>(i));
  std::vector<float> clips;
  for (int r = 0; r < kSize * kSize; ++r) clips.insert(clips.end(), {0.25f, 0.75f});
  ColumnBands bands;
  computeColumnBands(g, d, clips, kSize, kSize, 1, 1, bands);
  const int kp = bands.texelsPerRow;
  ASSERT_EQ(kp, 2);
  int checked = 0;
  for (int c = 0; c < kBandWindows * kSize; ++c)
    for (int j = 0; j < n; ++j) {
      const float* row = bands.t.data() + (static_cast<std::size_t>(c) * n + j) * kp * 4;
      const float scale = bands.scale[static_cast<std::size_t>(c) * kp * 4 + j];
      EXPECT_GT(scale, 0.0f) << c << " " << j;
      EXPECT_EQ(row[n], scale) << c << " " << j;
      for (int k = n + 1; k < 4 * kp; ++k) EXPECT_EQ(row[k], 0.0f) << c << " " << j << " " << k;
      ++checked;
    }
  EXPECT_EQ(checked, kBandWindows * kSize * n);
}

// A band's local basis is the global one moved: Σ_j N^b_qj T_pbjk at w' equals g at (u_p, v_q, w)
// for w = w0 + w' (w1 − w0) (to float's rounding), and its v derivative is the global v's; T'
// with the global basis gives the u derivative.
TEST(ColumnBands, TheBandsDescribeTheSamePolynomial) {
  const Scene scene = compactTestScene(4);
  const FrustumMap map(scene.effectiveCamera(), scene.clip, 1.0);
  constexpr int d = 3, n = d + 1, kSize = 16;
  // g = (1 + u) v w (the Bernstein coefficients of u in u are i / d, of v in v j / d, ...).
  std::vector<double> g(static_cast<std::size_t>(n) * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        g[static_cast<std::size_t>((i * n + j) * n + k)] = (1.0 + i / 3.0) * (j / 3.0) * (k / 3.0);
  const PixelBasis rowsBasis = makePixelBasis(kSize, d);
  std::vector<float> clips;
  computeClipIntervals(map, kSize, kSize, clips);
  ColumnBands bands;
  computeColumnBands(g, d, clips, kSize, kSize, 4, 1, bands);
  int rays = 0;
  for (int q = 0; q < kSize; ++q)
    for (int p = 0; p < kSize; ++p) {
      for (int i = 0; i < kBandWindows; ++i) {
        const std::size_t c = static_cast<std::size_t>((q / bands.bandRows) * kBandWindows + i) * kSize + p;
        const float w0 = bands.window[4 * c], w1 = bands.window[4 * c + 1];
        if (!(w0 < w1)) continue;
        rays += i == 0;
        std::array<double, n> coefficients{}, slope{}, across{};
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            const float tv = bands.t[(c * n + j) * bands.texelsPerRow * 4 + k];
            coefficients[static_cast<std::size_t>(k)] += bands.basis[(static_cast<std::size_t>(q) * n + j) * 4] * tv;
            slope[static_cast<std::size_t>(k)] += bands.basis[(static_cast<std::size_t>(q) * n + j) * 4 + 2] * tv;
            const float tu = bands.tPrime[(static_cast<std::size_t>(p) * n + j) * bands.texelsPerRow * 4 + k];
            across[static_cast<std::size_t>(k)] += rowsBasis.row(q)[j] * tu;
          }
        const double u = (p + 0.5) / kSize, v = (q + 0.5) / kSize;
        for (double local : {0.0, 0.3, 1.0}) {
          const double w = w0 + local * (w1 - w0);
          EXPECT_NEAR(evaluateBernstein(coefficients.data(), d, local), (1.0 + u) * v * w, 1e-6) << p << " " << q;
          EXPECT_NEAR(evaluateBernstein(slope.data(), d, local), (1.0 + u) * w, 1e-5) << p << " " << q;
          EXPECT_NEAR(evaluateBernstein(across.data(), d, w), v * w, 1e-6) << p << " " << q;
      }
      }
    }
  EXPECT_GT(rays, kSize * kSize / 2);
}


// firstRun on x (n x n, stride n) in its own precision: double-double as DoubleDoubles.
FirstRun searchOf(const std::vector<double>& x, int n, const DeepSearchBound& bound, double piece,
                  std::vector<double>& stack) {
  return firstRun(x.data(), n, n, bound.e0, bound.perSplit, piece, stack);
}
FirstRun searchOf(const std::vector<DoubleDouble>& x, int n, const DeepSearchBound& bound, double piece,
                  std::vector<double>& stack) {
  DoubleDoubles parts;
  parts.assign(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) parts.set(i, x[i]);
  return firstRun(parts, n, n, bound.e0, bound.perSplit, piece, stack);
}

// The deep search (firstRun) with its bound from deepSearchBound, and the search again in
// double-double with extendedSearchBound: T as the search gets it is within e0 of the exact T,
// and a piece may be dropped only where no polynomial that near T̂ vanishes. The adversarial
// case: the exact T(v, w) = (w - 0.3)^2 - ε has two roots 2 sqrt(ε) apart, and T̂ = T + 2ε
// (2ε = 0.9 e0, inside the bound: G's error ρ S) is positive everywhere, by ε at the least.
// Every piece near 0.3 has coefficients of one sign, but within e0 of zero, and must be kept:
// found, and the run holds the first root. With e0 too small (ε > e0 + de depth: e.g. 100x
// smaller, or without ρ) the search drops them all and says "no root, for certain". And a T̂
// beyond the bound everywhere, 3 e0 above the same parabola, is dropped whole (the search does
// drop). In double-double (ρ = 1e-26, as on the gallery) ε is below double's resolution of T.
template <typename Real>
void searchKeepsTheExactRoot(const char* precision, double rho, double piece,
                             DeepSearchBound (*boundOf)(int, double, double)) {
  for (const int d : {2, 4, 12, 40}) {
    const int n = d + 1;
    const DeepSearchBound bound = boundOf(d, rho, 1.0); // S = 1: every |T̂_jk| < 1
    const double eps = 0.45 * bound.e0;
    // Bernstein coefficients of (w - r)^2 + lift at degree d, r = 0.3 (as a double), the same for
    // every lane j (v), in Real's arithmetic.
    const auto parabola = [&](double lift) {
      std::vector<Real> x(static_cast<std::size_t>(n) * n);
      const Real r(0.3);
      for (int k = 0; k <= d; ++k) {
        const Real t = Real(k) / Real(d), square = Real(k * (k - 1.0)) / Real(d * (d - 1.0));
        const Real value = r * r - Real(2.0) * r * t + square + Real(lift);
        for (int j = 0; j < n; ++j) x[static_cast<std::size_t>(k) * n + j] = value;
      }
      return x;
    };
    std::vector<double> stack;
    const std::vector<Real> near = parabola(eps); // T + 2ε
    const FirstRun run = searchOf(near, n, bound, piece, stack);
    const double firstRoot = 0.3 - std::sqrt(eps);
    std::printf("%s, degree %d: e0 %.3g, ε %.3g; run [%.17f, %.17f], the exact first root %.17f\n", precision, d,
                bound.e0, eps, run.a, run.b, firstRoot);
    EXPECT_TRUE(run.found) << precision << ", degree " << d << ": a root within the bound dropped";
    EXPECT_LE(run.a, firstRoot) << precision << ", degree " << d;
    EXPECT_GE(run.b, firstRoot) << precision << ", degree " << d;
    const std::vector<Real> beyond = parabola(3.0 * bound.e0);
    EXPECT_FALSE(searchOf(beyond, n, bound, piece, stack).found)
        << precision << ", degree " << d;
  }
}

TEST(ColumnBands, DeepSearchKeepsEveryPieceTheExactRootMayBeIn) {
  // The finest piece: ε > its (h/2)^2, the dip of a parabola's polygon.
  searchKeepsTheExactRoot<double>("double", 1e-12, 0x1p-21, deepSearchBound);
  searchKeepsTheExactRoot<DoubleDouble>("double-double", 1e-26, 0x1p-45, extendedSearchBound);
}

// The windows past a deep band's run tile [from, to] in order, each starting where the one before
// it ends (empty ones left out), with floats for ends; over the nearer half their lengths grow
// from the run's by one factor, at most 16 (to float's rounding of the ends) with as few windows
// as that takes, or all five where five at 16 fall short; the farther half is in two halves.
// Zoomed in 10^7 the run is ~1e-7 of the rest.
TEST(ColumnBands, TheWindowsPastARunGrowGeometricallyThenHalveTheFarHalf) {
  constexpr int kCount = kDeepBandWindows - 1;
  for (const double first : {1e-7, 1e-5, 1e-3, 0.05, 0.4}) {
    const float from = 0.25f, to = 0.75f;
    Interval out[kCount];
    windowsPast(from, first, to, kCount, out);
    float end = from;
    int used = 0;
    double previous = first;
    std::vector<double> growth, lengths{first};
    const float middle = static_cast<float>(0.5 * (static_cast<double>(from) + to));
    for (int i = 0; i < kCount; ++i) {
      if (out[i].empty()) continue;
      ++used;
      EXPECT_EQ(static_cast<float>(out[i].lo), end) << first << " window " << i;
      EXPECT_LT(out[i].lo, out[i].hi) << first << " window " << i;
      EXPECT_EQ(static_cast<double>(static_cast<float>(out[i].hi)), out[i].hi) << "a float end";
      const double length = out[i].hi - out[i].lo;
      if (i < kCount - 2) {
        EXPECT_LE(out[i].hi, middle) << first << " window " << i;
        growth.push_back(length / previous);
        lengths.push_back(length);
        previous = length;
      }
      end = static_cast<float>(out[i].hi);
    }
    EXPECT_EQ(end, to) << first;
    EXPECT_EQ(out[kCount - 2].lo, middle) << first;
    EXPECT_EQ(out[kCount - 1].lo, static_cast<float>(0.5 * (static_cast<double>(middle) + to))) << first;
    // One factor (the first window is the run's length, to the floats' ulp of 3e-8 here), at most
    // 16 unless all five are used.
    const float ulp = std::nextafter(to, 1.0f) - to;
    for (std::size_t i = 1; i < growth.size(); ++i) {
      const double rounding = 2.0 * ulp / lengths[i + 1] + 2.0 * ulp / lengths[i] + 2.0 * ulp / lengths.back();
      EXPECT_NEAR(growth[i], growth.back(), rounding * growth.back() + 1e-6) << first << " window " << i;
      if (used < kCount) {
        EXPECT_LE(growth[i], 16.0 * (1.0 + 1e-5)) << first << " window " << i;
      }
    }
    // As few as the growth takes: for a run of 1e-7 of the rest all five, for 0.4 one.
    if (first == 1e-7) {
      EXPECT_EQ(used, kCount) << first;
    }
    if (first == 0.4) {
      EXPECT_EQ(used, 3) << first;
    }
  }
}

} // namespace
} // namespace sc
