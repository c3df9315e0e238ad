// Each column's bands of core/column_bands.h: T for the band's rows, restricted in w to its
// window, the window's halves or (zoomed in) a deep band's windows, and what root.frag reads of
// them. The steps of bandsOfColumns, in order: columnTop (the column's scales and T'), bandT,
// then deepWindows or the middle split, then writeWindows.
#include "core/column_bands_detail.h"

#include "core/bernstein.h"
#include "core/deep_bands.h"
#include "core/simd_clones.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sc::column_detail {
namespace {

// One thread's scratch, reused column after column.
struct Scratch {
  Scratch(int n, std::size_t nl)
      : t(nl), left(nl), right(nl), far(nl), prime(nl), primeLeft(nl), primeRight(nl), primeFar(nl),
        top(static_cast<std::size_t>(n)), band(static_cast<std::size_t>(n)), topPrime(static_cast<std::size_t>(n)),
        bandPrime(static_cast<std::size_t>(n)), mExtended(static_cast<std::size_t>(n)),
        slopeExtended(static_cast<std::size_t>(n)) {}
  std::vector<double> t, left, right, far, stack, prime, primeLeft, primeRight, primeFar;
  std::vector<double> top, band, topPrime, bandPrime;
  std::vector<DoubleDouble> mExtended, slopeExtended;
  std::vector<DoubleDouble> xWhole, xPart; // a deep band's T or T' in double-double
  bool primeTop = false; // topPrime and the double-double M_p, M'_p hold this column's (at its first deep band)
};

// The factors a job's deep bands share.
struct DeepFactors {
  // A deep band's windows take two splits more than the middle split's halves (18d for 15d), or
  // come from G in double-double: their scales carry the ratio of their bound to stageUnit's.
  double deep = 1.0, extended = 1.0;
  bool searched = false; // the deep search runs at all
};

DeepFactors deepFactorsOf(const Columns& job) {
  const double stage = job.out.stageUnit(job.search.stageError);
  return {deepSearchBound(job.degree, job.search.stageError, 1.0).e0 / stage * (1.0 + 1e-12),
          extendedStageUnit(job.degree, job.search.stageError) / stage * (1.0 + 1e-12),
          job.search.leafWidth > 0.0 && std::isfinite(job.search.stageError)};
}

// One band of one column: its windows (0 the whole, or a deep band's far rest; 1 and 2 the
// halves, or the run and the rest's nearer half) and a deep band's bounds.
struct BandWindows {
  Interval whole, lower, upper, beyond; // beyond: a deep band's window 0
  bool rays = false;         // some ray of the band meets the clip volume (and, deep, may have a root)
  bool split = false;        // windows 1 and 2 are parts of the whole
  float primeError = -1.0f;  // a deep band's e' (else no T' of its own)
  double tUnit = 0.0;        // and the factor of S in its T's bound (T^v's from it)
  double bandScale = 0.0;    // max_j m^b_j (a deep band's)
  double scaleFactor = 1.0;  // its m^b_j's, where its T comes from G in double-double
  bool deep() const { return primeError >= 0.0f; }
};

// max_k B_pjk, B_pjk = Σ_i M_pi |g_ijk| (g's layout: j n + k within i), into s.top; and
// T'_pjk = Σ_i M'_pi g_ijk into the column's texels of out.tPrime.
[[gnu::always_inline]] inline void columnTop(const Columns& job, int p, Scratch& s) {
  const int n = job.degree + 1, kp = (n + 3) / 4;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  const double* mp = job.m.row(p);
  std::fill(s.t.begin(), s.t.end(), 0.0);
  for (int i = 0; i < n; ++i) {
    const double* gi = job.absG.data() + i * nn;
    for (std::size_t jk = 0; jk < nn; ++jk) s.t[jk] += mp[i] * gi[jk];
  }
  for (int j = 0; j < n; ++j)
    s.top[static_cast<std::size_t>(j)] = *std::max_element(s.t.begin() + j * n, s.t.begin() + (j + 1) * n);
  const double* slope = job.m.derivativeRow(p);
  std::fill(s.t.begin(), s.t.end(), 0.0);
  for (int i = 0; i < n; ++i) {
    const double* gi = job.g.data() + i * nn;
    for (std::size_t jk = 0; jk < nn; ++jk) s.t[jk] += slope[i] * gi[jk];
  }
  float* tp = job.out.tPrime.data() + static_cast<std::size_t>(p) * n * kp * 4;
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k)
      tp[static_cast<std::size_t>(j) * kp * 4 + k] = static_cast<float>(s.t[static_cast<std::size_t>(j) * n + k]);
}

// m^b = R_v(max_k B_pjk) into s.band (the double restriction's own rounding, 6d 2^-53, in the
// 1e-12); T_kj = Σ_i M_pi g^b_ikj (index k, lanes j) into s.t, restricted in w to the whole
// window.
[[gnu::always_inline]] inline void bandT(const Columns& job, int p, const Band& rows, const Interval& whole,
                                         Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const double* mp = job.m.row(p);
  s.band = s.top;
  restrictBernstein(s.band.data(), n, 1, 1, rows.split, rows.v1);
  std::fill(s.t.begin(), s.t.end(), 0.0);
  for (int l = 0; l < n; ++l) {
    const double* gl = rows.g.data() + l * nl;
    for (std::size_t kj = 0; kj < nl; ++kj) s.t[kj] += mp[l] * gl[kj];
  }
  restrictBernstein(s.t.data(), n, lanes, lanes, whole.lo, whole.hi);
}

// The column's max_k Σ_i |M'_pi| |g_ijk| (s.topPrime) and its M_p, M'_p in double-double, once
// a column (at its first deep band).
[[gnu::always_inline]] inline void columnPrimeTop(const Columns& job, int p, Scratch& s) {
  if (s.primeTop) return;
  const int n = job.degree + 1;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  const double* slope = job.m.derivativeRow(p);
  std::fill(s.prime.begin(), s.prime.end(), 0.0);
  for (int i = 0; i < n; ++i) {
    const double* gi = job.absG.data() + i * nn;
    for (std::size_t jk = 0; jk < nn; ++jk) s.prime[jk] += std::fabs(slope[i]) * gi[jk];
  }
  for (int j = 0; j < n; ++j)
    s.topPrime[static_cast<std::size_t>(j)] = *std::max_element(s.prime.begin() + j * n, s.prime.begin() + (j + 1) * n);
  const DoubleDouble u((p + 0.5) / job.width);
  bernsteinBasis<DoubleDouble>(job.degree, u, s.mExtended.data());
  bernsteinDerivativeBasis<DoubleDouble>(job.degree, u, s.slopeExtended.data());
  s.primeTop = true;
}

// A deep band's T and T' on its three windows (parts [at, until], [until, middle] and
// [middle, 1] of the whole), from T and T' in double.
[[gnu::always_inline]] inline void deepPartsInDouble(const Columns& job, int p, const Band& rows,
                                                     const Interval& whole, double at, double until, double middle,
                                                     Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const auto restrictTo = [&](const std::vector<double>& source, std::vector<double>& part, double x0, double x1) {
    part = source;
    restrictBernstein(part.data(), n, lanes, lanes, x0, x1);
  };
  restrictTo(s.t, s.left, at, until);
  restrictTo(s.t, s.right, until, middle);
  restrictTo(s.t, s.far, middle, 1.0);
  const double* slope = job.m.derivativeRow(p);
  std::fill(s.prime.begin(), s.prime.end(), 0.0);
  for (int l = 0; l < n; ++l) {
    const double* gl = rows.g.data() + l * nl;
    for (std::size_t kj = 0; kj < nl; ++kj) s.prime[kj] += slope[l] * gl[kj];
  }
  restrictBernstein(s.prime.data(), n, lanes, lanes, whole.lo, whole.hi);
  restrictTo(s.prime, s.primeLeft, at, until);
  restrictTo(s.prime, s.primeRight, until, middle);
  restrictTo(s.prime, s.primeFar, middle, 1.0);
}

// The same from G in double-double, each window from w in [0, 1].
[[gnu::always_inline]] inline void deepPartsExtended(const Columns& job, const Band& rows, const BandWindows& bw,
                                                     double m, bool threeWindows, Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const auto windowsOf = [&](const DoubleDouble* basis, std::vector<double>& lower0, std::vector<double>& upper0,
                             std::vector<double>& far0) {
    contractExtended(rows.gExtended, basis, n, nl, s.xWhole);
    const std::pair<double, double> parts[] = {{bw.lower.lo, bw.lower.hi}, {bw.upper.lo, bw.upper.hi}, {m, bw.whole.hi}};
    std::vector<double>* into[] = {&lower0, &upper0, &far0};
    for (int w = 0; w < (threeWindows ? 3 : 2); ++w) {
      s.xPart = s.xWhole;
      restrictExtended(s.xPart.data(), n, lanes, lanes, parts[w].first, parts[w].second);
      for (std::size_t kj = 0; kj < nl; ++kj) (*into[w])[kj] = static_cast<double>(s.xPart[kj]);
    }
  };
  windowsOf(s.mExtended.data(), s.left, s.right, s.far);
  windowsOf(s.slopeExtended.data(), s.primeLeft, s.primeRight, s.primeFar);
}

// The deep search of a band whose pieces are under kDeepPiece of its window: the first run of
// pieces that may hold a root, then the rest in two at its middle (a far sheet behind the node is
// rarely decided in float on one window of most of the depth): windows 1, 2 and 0, searched in
// that order (root.frag), [w0, a) holding no root. Their T and T', and the bounds e' and tUnit.
// Returns whether the band is deep; clears bw.rays where no ray of the band has a root in its
// window, for certain.
[[gnu::always_inline]] inline bool deepWindows(const Columns& job, int p, const Band& rows, const DeepFactors& factors,
                                               double piece, BandWindows& bw, Scratch& s) {
  const Interval whole = bw.whole;
  const double length = whole.hi - whole.lo;
  // T's error, and 3d 2^-53 S more a split of the search (S <= max_j m^b_j: N is convex).
  bw.bandScale = *std::max_element(s.band.begin(), s.band.end());
  const DeepSearchBound bound = deepSearchBound(job.degree, job.search.stageError, bw.bandScale * (1.0 + 1e-12));
  const FirstRun run = firstRun(s.t.data(), job.degree + 1, laneStride(job.degree + 1), bound.e0, bound.perSplit,
                                piece, s.stack);
  bw.rays = run.found;
  const float a = std::max(static_cast<float>(whole.lo), floatBelow(whole.lo + run.a * length));
  const float c = floatAbove(whole.lo + run.b * length);
  if (!(run.found && a < c && c < whole.hi)) return false;
  const BandHalves rest = bandHalves({c, whole.hi});
  const double m = rest.split ? rest.middle : whole.hi;
  bw.lower = {a, c};
  bw.upper = {c, m};
  bw.beyond = rest.split ? Interval{m, whole.hi} : Interval{};
  bw.split = true;
  const double at = (bw.lower.lo - whole.lo) / length, until = (bw.lower.hi - whole.lo) / length;
  const double middle = rest.split ? (m - whole.lo) / length : 1.0;
  const bool extended = !rows.gExtended.empty(); // from G in double-double where there is one
  columnPrimeTop(job, p, s);
  if (!extended) deepPartsInDouble(job, p, rows, whole, at, until, middle, s);
  s.bandPrime = s.topPrime;
  restrictBernstein(s.bandPrime.data(), job.degree + 1, 1, 1, rows.split, rows.v1);
  const double sPrime = *std::max_element(s.bandPrime.begin(), s.bandPrime.end());
  double splits = deepSearchBound(job.degree, 0.0, 1.0).e0; // (18d + 3) 2^-53
  bw.scaleFactor = factors.deep;
  if (extended) {
    deepPartsExtended(job, rows, bw, m, rest.split, s);
    bw.scaleFactor = factors.extended;
    splits = (18.0 * job.degree + 3.0) * 0x1p-100;
  }
  bw.primeError = static_cast<float>(
      (splits * sPrime + 2.0 * job.degree * job.search.stageError * job.search.largestCoefficient) * (1.0 + 1e-5) *
      kFloatRoundUp);
  bw.tUnit = splits + job.search.stageError;
  return true;
}

// The band's three windows of column p into out: each window's interval and a deep band's e'
// and e^v (uBandWindow), its T (and a deep band's T' and T^v) as floats and its scales m^b_j.
// A window too narrow to halve at a float is its own left half, with no right half: root.frag
// searches the halves alone from degree 13, and an empty left half would drop its rays.
// A deep band: windows 1, 2, 0 are the run, the rest's halves; its window 0's texel says so
// (w > 0) even where that window is empty.
[[gnu::always_inline]] inline void writeWindows(const Columns& job, int p, int b, const Band& rows,
                                                const BandWindows& bw, const Scratch& s) {
  const int n = job.degree + 1, kp = (n + 3) / 4, lanes = laneStride(n);
  ColumnBands& out = job.out;
  const bool deepBand = bw.deep();
  const Interval windows[kBandWindows] = {deepBand ? bw.beyond : bw.whole, bw.split ? bw.lower : bw.whole, bw.upper};
  const std::vector<double>* parts[kBandWindows] = {deepBand ? &s.far : &s.t, bw.split ? &s.left : &s.t, &s.right};
  for (int i = 0; i < kBandWindows; ++i) {
    const std::size_t c = static_cast<std::size_t>(b * kBandWindows + i) * job.width + p;
    float* window = out.window.data() + c * 4;
    const bool used = bw.rays && (deepBand ? !windows[i].empty() : i < 2 || bw.split);
    window[0] = used ? static_cast<float>(windows[i].lo) : 2.0f;
    window[1] = used ? static_cast<float>(windows[i].hi) : -1.0f;
    window[2] = deepBand ? bw.primeError : 0.0f;
    window[3] = deepBand ? 1e-37f : 0.0f;
    if (!used) continue;
    if (deepBand) {
      const std::vector<double>& x = i == 0 ? s.primeFar : i == 1 ? s.primeLeft : s.primeRight;
      float* tc = out.tPrimeBands.data() + c * n * kp * 4;
      for (int j = 0; j < n; ++j) {
        float* row = tc + static_cast<std::size_t>(j) * kp * 4;
        for (int k = 0; k < n; ++k) row[k] = static_cast<float>(x[static_cast<std::size_t>(k) * lanes + j]);
        std::fill(row + n, row + kp * 4, 0.0f);
      }
      window[3] = derivativeInV(*parts[i], n, lanes, rows.v1 - rows.v0, bw.tUnit * bw.bandScale,
                                out.tVBands.data() + c * n * kp * 4, kp);
    }
    const std::vector<double>& x = *parts[i];
    float* tc = out.t.data() + c * n * kp * 4;
    float* sc = out.scale.data() + c * kp * 4;
    for (int j = 0; j < n; ++j) {
      float* row = tc + static_cast<std::size_t>(j) * kp * 4;
      for (int k = 0; k < n; ++k) row[k] = static_cast<float>(x[static_cast<std::size_t>(k) * lanes + j]);
      std::fill(row + n, row + kp * 4, 0.0f); // the padding (computeColumnBands leaves T unfilled)
      sc[j] = static_cast<float>(s.band[static_cast<std::size_t>(j)] * bw.scaleFactor * (1.0 + 1e-12) * kFloatRoundUp);
      if (scaleInPadding(job.degree)) row[n] = sc[j];
    }
  }
}

} // namespace

SC_SIMD_CLONES void bandsOfColumns(const Columns& job, int from, int to) {
  const int n = job.degree + 1, lanes = laneStride(n);
  Scratch s(n, static_cast<std::size_t>(n) * lanes);
  const DeepFactors factors = deepFactorsOf(job);
  int deepBands = 0;
  for (int p = from; p < to; ++p) {
    columnTop(job, p, s);
    s.primeTop = false;
    for (int b = 0; b < job.out.bands; ++b) {
      const Band& rows = job.bands[static_cast<std::size_t>(b)];
      BandWindows bw;
      bw.whole = job.windows[static_cast<std::size_t>(b) * job.width + p];
      // The whole window by two splits in w; its halves by one more, of that, at the float wm
      // (bandHalves), both parts of one de Casteljau triangle; or, in a deep band, at the run
      // that holds its surface (BandDepthSearch), by two more.
      const BandHalves halves = bandHalves(bw.whole);
      bw.rays = bw.whole.lo < bw.whole.hi;
      bw.split = halves.split;
      bw.lower = {bw.whole.lo, halves.middle};
      bw.upper = {halves.middle, bw.whole.hi};
      if (bw.rays) {
        bandT(job, p, rows, bw.whole, s);
        const double piece = job.search.leafWidth / (bw.whole.hi - bw.whole.lo);
        const bool deep = factors.searched && piece < kDeepPiece && deepWindows(job, p, rows, factors, piece, bw, s);
        deepBands += deep ? 1 : 0;
        if (!deep && halves.split) {
          s.right = s.t;
          splitBernstein(s.right.data(), s.left.data(), n, lanes, lanes, halves.at);
        }
      }
      writeWindows(job, p, b, rows, bw, s);
    }
  }
  job.deepBands.fetch_add(deepBands);
}

} // namespace sc::column_detail
