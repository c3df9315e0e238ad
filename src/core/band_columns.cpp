// Each column's bands of core/column_bands.h: T for the band's rows, restricted in w to its
// window, the window's halves or (zoomed in) a deep band's windows, and what root.frag reads of
// them. The steps of bandsOfColumns, in order: columnTop (the column's scales and T'), bandT,
// then deepWindows or the middle split (from kHalvesInDoubleDoubleFrom in double-double,
// halvesExtended), then writeWindows.
#include "core/column_bands_detail.h"

#include "core/bernstein.h"
#include "core/deep_bands.h"
#include "core/simd_clones.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace sc::column_detail {
namespace {

// One thread's scratch, reused column after column.
struct Scratch {
  Scratch(int n, std::size_t nl)
      : t(nl), prime(nl), top(static_cast<std::size_t>(n)), band(static_cast<std::size_t>(n)),
        topPrime(static_cast<std::size_t>(n)), bandPrime(static_cast<std::size_t>(n)),
        mExtended(static_cast<std::size_t>(n)), slopeExtended(static_cast<std::size_t>(n)) {
    for (std::vector<double>& x : part) x.resize(nl);
    for (std::vector<double>& x : partPrime) x.resize(nl);
  }
  std::vector<double> t, stack, prime;
  // Window i's T and T' (a deep band's, or the halves' T as parts 1 and 2; the whole's is t).
  std::array<std::vector<double>, kDeepBandWindows> part, partPrime;
  std::vector<double> top, band, topPrime, bandPrime;
  std::vector<DoubleDouble> mExtended, slopeExtended;
  DoubleDoubles xWhole, xPart, xLeft; // a deep band's T and T' in double-double, side by side
  std::vector<double> near, before; // the hinted search's T on its pieces, and on [w0, h]
  std::vector<double> hint;         // each band's run start in w in the column before, or NaN
  std::vector<double> stackExtended;  // the refined search's scratch
  bool primeTop = false;      // topPrime holds this column's (at its first deep band)
  bool basisExtended = false; // mExtended, slopeExtended hold this column's M_p, M'_p in double-double
};

// The factors a job's bands share.
struct DeepFactors {
  // A deep band's windows take two splits more than the middle split's halves (18d for 15d), or
  // come from G in double-double (as every band's do from kHalvesInDoubleDoubleFrom): their
  // scales carry the ratio of their bound to stageUnit's.
  double deep = 1.0, extended = 1.0;
  bool searched = false;      // the deep search runs at all
  bool halvesExtended = false; // the halves come from G in double-double (halvesInDoubleDouble)
};

DeepFactors deepFactorsOf(const Columns& job) {
  const double stage = job.out.stageUnit(job.search.stageError);
  return {deepSearchBound(job.degree, job.search.stageError, 1.0).e0 / stage * (1.0 + 1e-12),
          extendedStageUnit(job.degree, job.search.stageError) / stage * (1.0 + 1e-12),
          job.search.leafWidth > 0.0 && std::isfinite(job.search.stageError), halvesInDoubleDouble(job.degree)};
}

// Rows k < n of x (lanes j < n at stride `stride`, from lane `offset`) rounded to double into
// `to` (index k at stride `lanes`).
void roundRows(const DoubleDoubles& x, int n, int stride, int offset, double* to, int lanes) {
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      const std::size_t at = static_cast<std::size_t>(k) * stride + offset + j;
      to[static_cast<std::size_t>(k) * lanes + j] = x.hi[at] + x.lo[at];
    }
}

// One band of one column: its windows (0 the whole, or a deep band's farthest; 1 and 2 the
// halves, or the run and the first past it; from 3 on a deep band's others, nearer than 0's) and
// a deep band's bounds.
struct BandWindows {
  Interval whole;                        // the union of the band's clip intervals
  Interval window[kDeepBandWindows];     // root.frag's windows; empty: unused
  bool rays = false;         // some ray of the band meets the clip volume (and, deep, may have a root)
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
// 1e-12); and, where `inDouble`, T_kj = Σ_i M_pi g^b_ikj (index k, lanes j) into s.t, restricted
// in w to the whole window (not where the band's halves come from G in double-double alone).
[[gnu::always_inline]] inline void bandT(const Columns& job, int p, const Band& rows, const Interval& whole,
                                         bool inDouble, Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const double* mp = job.m.row(p);
  s.band = s.top;
  restrictBernstein(s.band.data(), n, 1, 1, rows.split, rows.v1);
  if (!inDouble) return;
  std::fill(s.t.begin(), s.t.end(), 0.0);
  for (int l = 0; l < n; ++l) {
    const double* gl = rows.g.data() + l * nl;
    for (std::size_t kj = 0; kj < nl; ++kj) s.t[kj] += mp[l] * gl[kj];
  }
  restrictBernstein(s.t.data(), n, lanes, lanes, whole.lo, whole.hi);
}

// The column's M_p, M'_p in double-double, once a column.
[[gnu::always_inline]] inline void columnExtendedBasis(const Columns& job, int p, Scratch& s) {
  if (s.basisExtended) return;
  const DoubleDouble u((p + 0.5) / job.width);
  bernsteinBasis<DoubleDouble>(job.degree, u, s.mExtended.data());
  bernsteinDerivativeBasis<DoubleDouble>(job.degree, u, s.slopeExtended.data());
  s.basisExtended = true;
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
  columnExtendedBasis(job, p, s);
  s.primeTop = true;
}

// The halves of a band that is not deep from G in double-double (halvesInDoubleDouble): T from
// it, restricted to the whole window, into s.t, and split at the float middle into s.part[1]
// and s.part[2], all rounded to double. Within extendedStageUnit's levels: 2d in v, d + 3 for M,
// 2d + d in w.
[[gnu::always_inline]] inline void halvesExtended(const Columns& job, int p, const Band& rows, const BandWindows& bw,
                                                  const BandHalves& halves, Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  columnExtendedBasis(job, p, s);
  contractExtended(rows.gExtended, s.mExtended.data(), nullptr, n, lanes, s.xWhole);
  restrictExtended(s.xWhole, n, n, n, bw.whole.lo, bw.whole.hi);
  roundRows(s.xWhole, n, n, 0, s.t.data(), lanes);
  if (!halves.split) return;
  s.xLeft.assign(s.xWhole.size());
  splitExtended(s.xWhole, s.xLeft, n, n, n, halves.at); // xWhole: the right half
  roundRows(s.xLeft, n, n, 0, s.part[1].data(), lanes);
  roundRows(s.xWhole, n, n, 0, s.part[2].data(), lanes);
}

// A deep band's T and T' on its windows (bw.window), from T and T' in double (restricted to
// the whole, in its parameter).
[[gnu::always_inline]] inline void deepPartsInDouble(const Columns& job, int p, const Band& rows,
                                                     const BandWindows& bw, Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  const std::size_t nl = static_cast<std::size_t>(n) * lanes;
  const double* slope = job.m.derivativeRow(p);
  std::fill(s.prime.begin(), s.prime.end(), 0.0);
  for (int l = 0; l < n; ++l) {
    const double* gl = rows.g.data() + l * nl;
    for (std::size_t kj = 0; kj < nl; ++kj) s.prime[kj] += slope[l] * gl[kj];
  }
  const Interval& whole = bw.whole;
  restrictBernstein(s.prime.data(), n, lanes, lanes, whole.lo, whole.hi);
  const double length = whole.hi - whole.lo;
  for (int i = 0; i < kDeepBandWindows; ++i) {
    const Interval& w = bw.window[i];
    if (w.empty()) continue;
    const double x0 = (w.lo - whole.lo) / length, x1 = w.hi < whole.hi ? (w.hi - whole.lo) / length : 1.0;
    s.part[static_cast<std::size_t>(i)] = s.t;
    restrictBernstein(s.part[static_cast<std::size_t>(i)].data(), n, lanes, lanes, x0, x1);
    s.partPrime[static_cast<std::size_t>(i)] = s.prime;
    restrictBernstein(s.partPrime[static_cast<std::size_t>(i)].data(), n, lanes, lanes, x0, x1);
  }
}

// Whether every ray of the band crosses the surface inside a window for certain, so that
// root.frag never reads the windows past it: T's first and last coefficients on the window
// (T_0j, T_dj of x, its values at the window's ends in each lane j) of opposite signs beyond e
// (T's bound on it), and every row's clip interval that meets the clip volume holding the
// window. Then each ray's polynomial, Σ_j N_qj T_kj with N convex, changes sign over the
// window, and its search there cannot end with "no root, for certain".
bool crossesInTheWindow(const Columns& job, int p, const Band& rows, const DoubleDoubles& x, int both,
                        const Interval& window, double e) {
  const int n = job.degree + 1;
  const std::size_t last = static_cast<std::size_t>(job.degree) * both;
  if (certainSign(x.hi.data(), x.lo.data(), n, e) * certainSign(x.hi.data() + last, x.lo.data() + last, n, e) >= 0)
    return false;
  for (int q = rows.first; q <= rows.last; ++q) {
    const float* clip = job.clip.data() + 2 * (static_cast<std::size_t>(q) * job.width + p);
    if (clip[0] < clip[1] && !(clip[0] <= window.lo && window.hi <= clip[1])) return false;
  }
  return true;
}

// The same from G in double-double: T and T' side by side (contractExtended) restricted to
// [the run's start, w1], then split at each window's end in search order (1, 2, .., 0), the left
// part the window's: one split a window, and consecutive windows meet where one split parts
// them. Each window takes at most kDeepBandWindows − 1 splits after the restriction, within
// extendedStageUnit's 18d + 3 levels (2d in v, d + 3 for M, 2d + (kDeepBandWindows − 1) d in w).
// Where every ray of the band crosses in a window (crossesInTheWindow), or T past a window has
// one sign beyond its bound (no root there for any ray), the windows past it are left empty,
// and their splits are not made. contracted: s.xWhole holds T and T' already (refinedRun).
[[gnu::always_inline]] inline void deepPartsExtended(const Columns& job, int p, const Band& rows, BandWindows& bw,
                                                     bool contracted, Scratch& s) {
  static_assert(2 + 1 + 2 + (kDeepBandWindows - 1) <= 18, "a deep window's levels within extendedStageUnit");
  const int n = job.degree + 1, lanes = laneStride(n), both = 2 * n;
  if (!contracted) contractExtended(rows.gExtended, s.mExtended.data(), s.slopeExtended.data(), n, lanes, s.xWhole);
  s.xPart = s.xWhole; // the rest: [at, w1]
  double at = bw.window[1].lo;
  const double end = bw.whole.hi;
  restrictExtended(s.xPart, n, both, both, at, end);
  s.xLeft.assign(s.xPart.size());
  const double e = extendedStageUnit(job.degree, job.search.stageError) * bw.bandScale * (1.0 + 1e-12);
  for (int step = 1; step <= kDeepBandWindows; ++step) {
    const int i = step == kDeepBandWindows ? 0 : step;
    const Interval& w = bw.window[i];
    if (w.empty()) continue;
    const DoubleDoubles* x = &s.xPart;
    if (w.hi < end) {
      splitExtended(s.xPart, s.xLeft, n, both, both, (w.hi - at) / (end - at));
      x = &s.xLeft;
      at = w.hi;
    }
    roundRows(*x, n, both, 0, s.part[static_cast<std::size_t>(i)].data(), lanes);
    roundRows(*x, n, both, n, s.partPrime[static_cast<std::size_t>(i)].data(), lanes);
    if (step < kDeepBandWindows &&
        (crossesInTheWindow(job, p, rows, *x, both, w, e) ||
         (x != &s.xPart && hasOneSign(s.xPart.hi.data(), s.xPart.lo.data(), n, both, e)))) {
      for (int past = step + 1; past <= kDeepBandWindows; ++past) bw.window[past == kDeepBandWindows ? 0 : past] = {};
      return;
    }
  }
}

// The double search's run searched again in double-double: T from G in double-double (into
// s.xWhole, w in [0, 1], with T' beside it for the windows), T restricted to [A, w1] (A the
// run's start: [w0, A) holds no root for certain), with extendedSearchBound. Why: zoomed in
// 10^7 onto a node, f near it is below the double search's e0 for ~1e-6 of the depth either side
// (e0 ~ 1e-14 S against f ~ r^2 near a node), and the double run of kDoubleRunPieces pieces ends
// there, before the surface. The run it returns is in the whole window's parameter.
FirstRun refinedRun(const Columns& job, const Band& rows, const Interval& whole, const FirstRun& run, double piece,
                    double scale, Scratch& s) {
  const int n = job.degree + 1, both = 2 * n;
  const double length = whole.hi - whole.lo, start = whole.lo + run.a * length;
  contractExtended(rows.gExtended, s.mExtended.data(), s.slopeExtended.data(), n, laneStride(n), s.xWhole);
  s.xPart = s.xWhole;
  restrictExtended(s.xPart, n, both, n, start, whole.hi); // T alone
  const double part = whole.hi - start;
  const DeepSearchBound bound = extendedSearchBound(job.degree, job.search.stageError, scale * (1.0 + 1e-12));
  const FirstRun local =
      firstRun(s.xPart, n, both, bound.e0, bound.perSplit, piece * length / part, s.stackExtended);
  FirstRun out;
  out.found = local.found;
  out.a = (start + local.a * part - whole.lo) / length;
  out.b = (start + local.b * part - whole.lo) / length;
  return out;
}

// The double search of T (s.t, on the whole window) from the column before's run start, `at`
// (in w): [w0, h) holds no root for certain where T's left part at h, kHintMargin pieces before
// it, has one sign beyond the bound with one split more; then the search runs on the
// kHintPieces pieces from h, restricted to them by one more split. Its bound there is the whole
// window's search's at the same piece width (as many splits as that search's, at least the two
// these took): a tighter one drops more pieces, fewer runs are full, fewer are searched again in
// double-double, and more rays went to the CPU (docs/benchmarks.md, "Behind the code").
// Its run, in the whole window's parameter, where it closes within them; else found false, and
// the caller searches the whole window. Why: the search of the whole window descends ~20 levels
// to the run's first piece, a split each, where neighbouring columns' runs start within a few
// pieces of each other.
FirstRun hintedRun(const Columns& job, const Interval& whole, double at, double piece, const DeepSearchBound& bound,
                   int runPieces, Scratch& s) {
  constexpr int kHintMargin = 8, kHintLevels = 8, kHintPieces = 1 << kHintLevels;
  const int n = job.degree + 1, lanes = laneStride(n);
  const double length = whole.hi - whole.lo, h = (at - whole.lo) / length - kHintMargin * piece,
               span = kHintPieces * piece;
  if (!(h > 0.0 && h + span < 1.0)) return {};
  s.near = s.t;
  s.before.resize(s.near.size());
  splitBernstein(s.near.data(), s.before.data(), n, lanes, lanes, h); // near: [h, 1], before: [0, h]
  if (!hasOneSign(s.before.data(), nullptr, n, lanes, bound.e0 + bound.perSplit)) return {};
  restrictBernstein(s.near.data(), n, lanes, lanes, 0.0, span / (1.0 - h)); // [h, h + span]
  const int levels = std::max(2, static_cast<int>(std::ceil(-std::log2(piece))) - kHintLevels);
  const FirstRun local = firstRun(s.near.data(), n, lanes, bound.e0 + levels * bound.perSplit, bound.perSplit,
                                  1.0 / kHintPieces, s.stack, runPieces);
  if (!local.closed) return {};
  FirstRun out = local;
  out.a = h + local.a * span;
  out.b = h + local.b * span;
  return out;
}

// The deep search of a band whose pieces are under kDeepPiece of its window: the first run of
// pieces that may hold a root (window 1), then the rest in windows whose lengths grow
// geometrically from the run's (windowsPast: 2, 3, .., and 0 the farthest), searched in that
// order (root.frag), [w0, a) holding no root. Why geometric: a ray that passes by the node has
// f there of the node's tiny scale, and a window much longer than its distance from the node
// holds values up to (length / distance)^d larger, which float's rounding of them drowns
// (docs/benchmarks.md, "Deep zoom: the search again in double-double"). Their T and T',
// and the bounds e' and tUnit. Returns whether the band is deep; clears bw.rays where no ray of
// the band has a root in its window, for certain.
[[gnu::always_inline]] inline bool deepWindows(const Columns& job, int p, int b, const Band& rows,
                                               const DeepFactors& factors, double piece, BandWindows& bw, Scratch& s) {
  const Interval whole = bw.whole;
  const double length = whole.hi - whole.lo;
  // T's error, and 3d 2^-53 S more a split of the search (S <= max_j m^b_j: N is convex).
  bw.bandScale = *std::max_element(s.band.begin(), s.band.end());
  const DeepSearchBound bound = deepSearchBound(job.degree, job.search.stageError, bw.bandScale * (1.0 + 1e-12));
  const bool extended = !rows.gExtended.empty(); // from G in double-double where there is one
  const int runPieces = extended ? kDoubleRunPieces : kRunPieces;
  double& hint = s.hint[static_cast<std::size_t>(b)];
  FirstRun run;
  if (!std::isnan(hint)) run = hintedRun(job, whole, hint, piece, bound, runPieces, s);
  if (!run.found)
    run = firstRun(s.t.data(), job.degree + 1, laneStride(job.degree + 1), bound.e0, bound.perSplit, piece, s.stack,
                   runPieces);
  hint = run.found ? whole.lo + run.a * length : std::nan("");
  const bool refined = run.full && extended; // s.xWhole holds T and T' from G in double-double
  if (refined) {
    columnPrimeTop(job, p, s);
    run = refinedRun(job, rows, whole, run, piece, bw.bandScale, s);
  }
  bw.rays = run.found;
  const float a = std::max(static_cast<float>(whole.lo), floatBelow(whole.lo + run.a * length));
  const float c = floatAbove(whole.lo + run.b * length);
  if (!(run.found && a < c && c < whole.hi)) return false;
  bw.window[1] = {a, c};
  Interval past[kDeepBandWindows - 1];
  windowsPast(c, c - a, static_cast<float>(whole.hi), kDeepBandWindows - 1, past);
  for (int i = 0; i + 1 < kDeepBandWindows; ++i) bw.window[i + 2 < kDeepBandWindows ? i + 2 : 0] = past[i];
  columnPrimeTop(job, p, s);
  s.bandPrime = s.topPrime;
  restrictBernstein(s.bandPrime.data(), job.degree + 1, 1, 1, rows.split, rows.v1);
  const double sPrime = *std::max_element(s.bandPrime.begin(), s.bandPrime.end());
  double splits = deepSearchBound(job.degree, 0.0, 1.0).e0; // (18d + 3) 2^-53
  bw.scaleFactor = factors.deep;
  if (extended) {
    deepPartsExtended(job, p, rows, bw, refined, s);
    bw.scaleFactor = factors.extended;
    splits = (18.0 * job.degree + 3.0) * 0x1p-100;
  } else {
    deepPartsInDouble(job, p, rows, bw, s);
  }
  bw.primeError = static_cast<float>(
      (splits * sPrime + 2.0 * job.degree * job.search.stageError * job.search.largestCoefficient) * (1.0 + 1e-5) *
      kFloatRoundUp);
  bw.tUnit = splits + job.search.stageError;
  return true;
}

// The band's windows of column p into out: each window's interval and a deep band's e'
// and e^v (uBandWindow), its T (and a deep band's T' and T^v) as floats and its scales m^b_j.
// A window too narrow to halve at a float is its own left half, with no right half: root.frag
// searches the halves alone from degree 13, and an empty left half would drop its rays.
// A deep band: windows 1, 2, .., 0 are the run and the windows past it; its window 0's texel
// says so (w > 0) even where that window is empty.
[[gnu::always_inline]] inline void writeWindows(const Columns& job, int p, int b, const Band& rows,
                                                const BandWindows& bw, bool split, const Scratch& s) {
  const int n = job.degree + 1, kp = (n + 3) / 4, lanes = laneStride(n);
  ColumnBands& out = job.out;
  const bool deepBand = bw.deep();
  const int windows = out.windowsPerBand;
  for (int i = 0; i < windows; ++i) {
    const std::size_t c = static_cast<std::size_t>(b * windows + i) * job.width + p;
    float* window = out.window.data() + c * 4;
    const bool used = bw.rays && !bw.window[i].empty();
    window[0] = used ? static_cast<float>(bw.window[i].lo) : 2.0f;
    window[1] = used ? static_cast<float>(bw.window[i].hi) : -1.0f;
    window[2] = deepBand ? bw.primeError : 0.0f;
    window[3] = deepBand ? 1e-37f : 0.0f;
    if (!used) continue;
    if (deepBand) {
      const std::vector<double>& x = s.partPrime[static_cast<std::size_t>(i)];
      float* tc = out.tPrimeBands.data() + c * n * kp * 4;
      for (int j = 0; j < n; ++j) {
        float* row = tc + static_cast<std::size_t>(j) * kp * 4;
        for (int k = 0; k < n; ++k) row[k] = static_cast<float>(x[static_cast<std::size_t>(k) * lanes + j]);
        std::fill(row + n, row + kp * 4, 0.0f);
      }
      window[3] = derivativeInV(s.part[static_cast<std::size_t>(i)], n, lanes, rows.v1 - rows.v0, bw.tUnit * bw.bandScale,
                                out.tVBands.data() + c * n * kp * 4, kp);
    }
    // The whole window's T is s.t, also where it is its own left half (too narrow to halve).
    const bool whole = !deepBand && (i == 0 || !split);
    const std::vector<double>& x = whole ? s.t : s.part[static_cast<std::size_t>(i)];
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

// Every band of column p into job.out; returns its deep bands.
[[gnu::always_inline]] inline int bandsOfColumn(const Columns& job, int p, const DeepFactors& factors, Scratch& s) {
  const int n = job.degree + 1, lanes = laneStride(n);
  int deepBands = 0;
  columnTop(job, p, s);
  s.primeTop = false;
  s.basisExtended = false;
  for (int b = 0; b < job.out.bands; ++b) {
    const Band& rows = job.bands[static_cast<std::size_t>(b)];
    BandWindows bw;
    bw.whole = job.windows[static_cast<std::size_t>(b) * job.width + p];
    // The whole window by two splits in w; its halves by one more, of that, at the float wm
    // (bandHalves), both parts of one de Casteljau triangle; or, in a deep band, at the run
    // that holds its surface (BandDepthSearch), by two more.
    // A window too narrow to halve at a float is its own left half, with no right half.
    const BandHalves halves = bandHalves(bw.whole);
    bw.rays = bw.whole.lo < bw.whole.hi;
    bw.window[0] = bw.whole;
    bw.window[1] = halves.split ? Interval{bw.whole.lo, halves.middle} : bw.whole;
    bw.window[2] = halves.split ? Interval{halves.middle, bw.whole.hi} : Interval{};
    if (bw.rays) {
      const double piece = job.search.leafWidth / (bw.whole.hi - bw.whole.lo);
      const bool searched = factors.searched && piece < kDeepPiece;
      const bool extendedHalves = factors.halvesExtended && !rows.gExtended.empty();
      bandT(job, p, rows, bw.whole, searched || !extendedHalves, s);
      const bool deep = searched && deepWindows(job, p, b, rows, factors, piece, bw, s);
      deepBands += deep ? 1 : 0;
      if (!deep && extendedHalves) {
        halvesExtended(job, p, rows, bw, halves, s);
        bw.scaleFactor = factors.extended;
      } else if (!deep && halves.split) {
        s.part[2] = s.t;
        splitBernstein(s.part[2].data(), s.part[1].data(), n, lanes, lanes, halves.at);
      }
    }
    writeWindows(job, p, b, rows, bw, halves.split, s);
  }
  return deepBands;
}

} // namespace

SC_SIMD_CLONES void bandsOfColumns(const Columns& job, std::atomic<int>& next) {
  const int n = job.degree + 1;
  Scratch s(n, static_cast<std::size_t>(n) * laneStride(n));
  const DeepFactors factors = deepFactorsOf(job);
  int deepBands = 0;
  for (int from = next.fetch_add(kColumnsPerTake); from < job.width; from = next.fetch_add(kColumnsPerTake)) {
    // Hints only from the columns of one take: which thread takes which columns is the
    // scheduler's, the windows must not be.
    s.hint.assign(static_cast<std::size_t>(job.out.bands), std::nan(""));
    for (int p = from; p < std::min(from + kColumnsPerTake, job.width); ++p)
      deepBands += bandsOfColumn(job, p, factors, s);
  }
  job.deepBands.fetch_add(deepBands);
}

} // namespace sc::column_detail
