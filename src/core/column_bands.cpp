#include "core/column_bands.h"

#include "core/bernstein.h"
#include "core/deep_bands.h"
#include "core/frustum_form.h"
#include "core/simd_clones.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>

namespace sc {
namespace {

// The lanes of the banded columns' w restrictions: index j, padded to a multiple of 4 with
// zeros, so that every row update runs over whole AVX2 vectors (at degree 12, 13 lanes left a
// scalar remainder a row; kernels of a constant lane count took little more off, not worth their
// dispatch). The padding lanes stay 0 and are never read out.
int laneStride(int n) { return (n + 3) & ~3; }

struct Band {
  int first = 0, last = 0; // image rows
  double v0 = 0.0, v1 = 1.0; // the exact interval of the restriction
  double split = 0.0;        // the v0 restrictBernstein was given (its a)
  std::vector<double> g;     // G restricted in v, laid out (i (d+1) + k) L + j, L = laneStride
  std::vector<DoubleDouble> gExtended; // the same from G in double-double (deep bands), or empty
};

// G restricted to [v0, v1] in v, transposed so that j runs fastest (the w restriction's lanes);
// and from `extended` too, where given.
Band restrictInV(const std::vector<double>& g, const std::vector<DoubleDouble>* extended, int n, int first, int last,
                 int height) {
  Band band;
  band.first = first;
  band.last = last;
  const double v0 = static_cast<double>(first) / height, v1 = static_cast<double>(last + 1) / height;
  band.split = v0;
  const int lanes = laneStride(n);
  std::vector<double> gi(static_cast<std::size_t>(n) * n);
  band.g.assign(static_cast<std::size_t>(n) * n * lanes, 0.0);
  for (int i = 0; i < n; ++i) {
    std::copy_n(g.begin() + static_cast<std::ptrdiff_t>(i) * n * n, n * n, gi.begin());
    band.v0 = restrictBernstein(gi.data(), n, n, n, v0, v1); // index j at stride n, lanes k
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        band.g[(static_cast<std::size_t>(i) * n + k) * lanes + j] = gi[static_cast<std::size_t>(j) * n + k];
  }
  band.v1 = v1;
  if (!extended) return band;
  std::vector<DoubleDouble> ge(static_cast<std::size_t>(n) * n);
  band.gExtended.assign(static_cast<std::size_t>(n) * n * lanes, DoubleDouble(0.0));
  for (int i = 0; i < n; ++i) {
    std::copy_n(extended->begin() + static_cast<std::ptrdiff_t>(i) * n * n, n * n, ge.begin());
    restrictExtended(ge.data(), n, n, n, v0, v1);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        band.gExtended[(static_cast<std::size_t>(i) * n + k) * lanes + j] = ge[static_cast<std::size_t>(j) * n + k];
  }
  return band;
}

// The union of the clip intervals of each column's rays in rows first..last, into
// windows[0 .. width): empty where none meets the clip volume. Row by row, so that the clip
// intervals are read in order: column by column, each row's read was a cache line of its own
// (a stride of the image's width).
void bandWindows(const std::vector<float>& clip, int width, int first, int last, Interval* windows) {
  std::vector<double> lo(static_cast<std::size_t>(width), 2.0), hi(static_cast<std::size_t>(width), -1.0);
  for (int q = first; q <= last; ++q) {
    const float* row = clip.data() + 2 * static_cast<std::size_t>(q) * width;
    for (int p = 0; p < width; ++p) {
      const float a = row[2 * p], b = row[2 * p + 1];
      if (!(a < b)) continue;
      lo[static_cast<std::size_t>(p)] = std::min<double>(lo[static_cast<std::size_t>(p)], a);
      hi[static_cast<std::size_t>(p)] = std::max<double>(hi[static_cast<std::size_t>(p)], b);
    }
  }
  for (int p = 0; p < width; ++p) {
    const double a = lo[static_cast<std::size_t>(p)], b = hi[static_cast<std::size_t>(p)];
    windows[p] = a < b ? Interval{a, b} : Interval{};
  }
}

// to_l <- w to_l + v from_l over one row of lanes (the same doubles as v from_l + w to_l: IEEE
// addition commutes); restrict, so that the compiler vectorizes it without runtime overlap checks.
[[gnu::always_inline]] inline void lerpRow(double* __restrict to, const double* __restrict from, int count, double w,
                                           double v) {
  for (int l = 0; l < count; ++l) to[l] = w * to[l] + v * from[l];
}

} // namespace

SC_SIMD_CLONES double restrictBernstein(double* x, int n, int s, int count, double a, double b) {
  const int d = n - 1;
  if (b < 1.0) { // the left part of the split at b: x_k <- (1 − b) x_{k−1} + b x_k, from the top
    const double o = 1.0 - b;
    for (int r = 1; r <= d; ++r)
      for (int k = d; k >= r; --k) {
        double* to = x + static_cast<std::ptrdiff_t>(k) * s;
        lerpRow(to, to - s, count, b, o);
      }
  }
  if (!(a > 0.0)) return 0.0;
  const double t = a / b, o = 1.0 - t; // the right part of [0, b] split at a / b
  for (int r = 1; r <= d; ++r)
    for (int k = 0; k <= d - r; ++k) {
      double* to = x + static_cast<std::ptrdiff_t>(k) * s;
      lerpRow(to, to + s, count, o, t);
    }
  return t * b;
}

SC_SIMD_CLONES void splitBernstein(double* x, double* left, int n, int s, int count, double t) {
  const int d = n - 1;
  const double o = 1.0 - t;
  std::copy_n(x, count, left);
  for (int r = 1; r <= d; ++r) { // in place: x_k <- o x_k + t x_{k+1}, so x ends as the right part
    for (int k = 0; k <= d - r; ++k) {
      double* to = x + static_cast<std::ptrdiff_t>(k) * s;
      lerpRow(to, to + s, count, o, t);
    }
    std::copy_n(x, count, left + static_cast<std::ptrdiff_t>(r) * s); // the left part's coefficient r
  }
}

namespace {

struct Columns {
  int degree, width;
  BandDepthSearch search;
  const std::vector<double>& g;
  std::vector<double> absG;
  const std::vector<Band>& bands;
  PixelBasis m;
  std::vector<Interval> windows; // band b's window of column p at b width + p (bandWindows)
  ColumnBands& out;
  std::atomic<int>& deepBands;
};

// Columns from..to − 1 of every band: 2 (d+1)^3 multiply-adds a column and band, 2 (d+1)^3
// more a column, and each window's restriction in w, (d+1) d² lerps.
SC_SIMD_CLONES void bandsOfColumns(const Columns& job, int from, int to) {
  const int n = job.degree + 1, kp = (n + 3) / 4, width = job.width, lanes = laneStride(n);
  const std::size_t nn = static_cast<std::size_t>(n) * n, nl = static_cast<std::size_t>(n) * lanes;
  ColumnBands& out = job.out;
  std::vector<double> t(nl), left(nl), right(nl), far(nl), stack, prime(nl), primeLeft(nl), primeRight(nl),
      primeFar(nl);
  std::vector<double> top(static_cast<std::size_t>(n)), band(static_cast<std::size_t>(n));
  std::vector<double> topPrime(static_cast<std::size_t>(n)), bandPrime(static_cast<std::size_t>(n));
  std::vector<DoubleDouble> mExtended(static_cast<std::size_t>(n)), slopeExtended(static_cast<std::size_t>(n));
  std::vector<DoubleDouble> xWhole, xPart; // a deep band's T or T' in double-double
  // A deep band's windows take two splits more than the middle split's halves (18d for 15d), or
  // come from G in double-double: their scales carry the ratio of their bound to stageUnit's.
  const double stage = out.stageUnit(job.search.stageError);
  const double deepFactor = deepSearchBound(job.degree, job.search.stageError, 1.0).e0 / stage * (1.0 + 1e-12);
  const double extendedFactor = extendedStageUnit(job.degree, job.search.stageError) / stage * (1.0 + 1e-12);
  const bool searched = job.search.leafWidth > 0.0 && std::isfinite(job.search.stageError);
  int deepBands = 0;
  for (int p = from; p < to; ++p) {
    const double* mp = job.m.row(p);
    // max_k B_pjk, B_pjk = Σ_i M_pi |g_ijk| (g's layout: j n + k within i).
    std::fill(t.begin(), t.end(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double* gi = job.absG.data() + i * nn;
      for (std::size_t jk = 0; jk < nn; ++jk) t[jk] += mp[i] * gi[jk];
    }
    for (int j = 0; j < n; ++j)
      top[static_cast<std::size_t>(j)] = *std::max_element(t.begin() + j * n, t.begin() + (j + 1) * n);
    // T'_pjk = Σ_i M'_pi g_ijk.
    const double* slope = job.m.derivativeRow(p);
    std::fill(t.begin(), t.end(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double* gi = job.g.data() + i * nn;
      for (std::size_t jk = 0; jk < nn; ++jk) t[jk] += slope[i] * gi[jk];
    }
    float* tp = out.tPrime.data() + static_cast<std::size_t>(p) * n * kp * 4;
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        tp[static_cast<std::size_t>(j) * kp * 4 + k] = static_cast<float>(t[static_cast<std::size_t>(j) * n + k]);
    bool primeTop = false; // topPrime and the double-double M_p, M'_p hold this column's (at its first deep band)
    for (int b = 0; b < out.bands; ++b) {
      const Band& rows = job.bands[static_cast<std::size_t>(b)];
      const Interval whole = job.windows[static_cast<std::size_t>(b) * width + p];
      // The whole window by two splits in w; its halves by one more, of that, at the float wm
      // (bandHalves), both parts of one de Casteljau triangle; or, in a deep band, at the run
      // that holds its surface (BandDepthSearch), by two more.
      const BandHalves halves = bandHalves(whole);
      bool rays = whole.lo < whole.hi; // some ray of the band meets the clip volume
      bool split = halves.split;
      Interval lower{whole.lo, halves.middle}, upper{halves.middle, whole.hi}, beyond; // beyond: a deep band's window 0
      float primeError = -1.0f; // a deep band's e' (else no T' of its own)
      double tUnit = 0.0;        // and the factor of S in its T's bound (T^v's from it)
      double bandScale = 0.0;    // max_j m^b_j (a deep band's)
      double scaleFactor = 1.0;  // its m^b_j's, where its T comes from G in double-double
      if (rays) {
        // m^b = R_v(max_k B_pjk) (the double restriction's own rounding, 6d 2^-53, in the 1e-12).
        band = top;
        restrictBernstein(band.data(), n, 1, 1, rows.split, rows.v1);
        // T_kj = Σ_i M_pi g^b_ikj (index k, lanes j), restricted in w to the whole window.
        std::fill(t.begin(), t.end(), 0.0);
        for (int l = 0; l < n; ++l) {
          const double* gl = rows.g.data() + l * nl;
          for (std::size_t kj = 0; kj < nl; ++kj) t[kj] += mp[l] * gl[kj];
        }
        restrictBernstein(t.data(), n, lanes, lanes, whole.lo, whole.hi);
        const double length = whole.hi - whole.lo, piece = job.search.leafWidth / length;
        bool deep = false;
        if (searched && piece < kDeepPiece) {
          // T's error, and 3d 2^-53 S more a split of the search (S <= max_j m^b_j: N is convex).
          bandScale = *std::max_element(band.begin(), band.end());
          const double s = bandScale * (1.0 + 1e-12);
          const DeepSearchBound bound = deepSearchBound(job.degree, job.search.stageError, s);
          const FirstRun run = firstRun(t.data(), n, lanes, bound.e0, bound.perSplit, piece, stack);
          rays = run.found; // else no ray of the band has a root in its window, for certain
          const float a = std::max(static_cast<float>(whole.lo), floatBelow(whole.lo + run.a * length));
          const float c = floatAbove(whole.lo + run.b * length);
          deep = run.found && a < c && c < whole.hi;
          if (deep) {
            // The run, then the rest in two at its middle (a far sheet behind the node is rarely
            // decided in float on one window of most of the depth): windows 1, 2 and 0, searched
            // in that order (root.frag), [w0, a) holding no root.
            const BandHalves rest = bandHalves({c, whole.hi});
            const double m = rest.split ? rest.middle : whole.hi;
            lower = {a, c};
            upper = {c, m};
            beyond = rest.split ? Interval{m, whole.hi} : Interval{};
            split = true;
            const double at = (lower.lo - whole.lo) / length, until = (lower.hi - whole.lo) / length;
            const double middle = rest.split ? (m - whole.lo) / length : 1.0;
            const auto restrictTo = [&](const std::vector<double>& source, std::vector<double>& part, double x0,
                                        double x1) {
              part = source;
              restrictBernstein(part.data(), n, lanes, lanes, x0, x1);
            };
            // From G in double-double where there is one (below); else T's and T''s parts in double.
            const bool extended = !rows.gExtended.empty();
            if (!extended) {
              restrictTo(t, left, at, until);
              restrictTo(t, right, until, middle);
              restrictTo(t, far, middle, 1.0);
            }
            // T' by the same restrictions, and its bound e' from max_k Σ_i |M'_pi| |g_ijk|.
            if (!primeTop) {
              std::fill(prime.begin(), prime.end(), 0.0);
              for (int i = 0; i < n; ++i) {
                const double* gi = job.absG.data() + i * nn;
                for (std::size_t jk = 0; jk < nn; ++jk) prime[jk] += std::fabs(slope[i]) * gi[jk];
              }
              for (int j = 0; j < n; ++j)
                topPrime[static_cast<std::size_t>(j)] =
                    *std::max_element(prime.begin() + j * n, prime.begin() + (j + 1) * n);
              const DoubleDouble u((p + 0.5) / width);
              bernsteinBasis<DoubleDouble>(job.degree, u, mExtended.data());
              bernsteinDerivativeBasis<DoubleDouble>(job.degree, u, slopeExtended.data());
              primeTop = true;
            }
            if (!extended) {
              std::fill(prime.begin(), prime.end(), 0.0);
              for (int l = 0; l < n; ++l) {
                const double* gl = rows.g.data() + l * nl;
                for (std::size_t kj = 0; kj < nl; ++kj) prime[kj] += slope[l] * gl[kj];
              }
              restrictBernstein(prime.data(), n, lanes, lanes, whole.lo, whole.hi);
              restrictTo(prime, primeLeft, at, until);
              restrictTo(prime, primeRight, until, middle);
              restrictTo(prime, primeFar, middle, 1.0);
            }
            bandPrime = topPrime;
            restrictBernstein(bandPrime.data(), n, 1, 1, rows.split, rows.v1);
            const double sPrime = *std::max_element(bandPrime.begin(), bandPrime.end());
            double splits = deepSearchBound(job.degree, 0.0, 1.0).e0; // (18d + 3) 2^-53
            scaleFactor = deepFactor;
            if (extended) { // T and T' of the three windows from G in double-double, each from w in [0, 1]
              const auto windowsOf = [&](const DoubleDouble* basis, std::vector<double>& lower0,
                                         std::vector<double>& upper0, std::vector<double>& far0) {
                contractExtended(rows.gExtended, basis, n, nl, xWhole);
                const std::pair<double, double> parts[] = {{lower.lo, lower.hi}, {upper.lo, upper.hi}, {m, whole.hi}};
                std::vector<double>* into[] = {&lower0, &upper0, &far0};
                for (int w = 0; w < (rest.split ? 3 : 2); ++w) {
                  xPart = xWhole;
                  restrictExtended(xPart.data(), n, lanes, lanes, parts[w].first, parts[w].second);
                  for (std::size_t kj = 0; kj < nl; ++kj) (*into[w])[kj] = static_cast<double>(xPart[kj]);
                }
              };
              windowsOf(mExtended.data(), left, right, far);
              windowsOf(slopeExtended.data(), primeLeft, primeRight, primeFar);
              scaleFactor = extendedFactor;
              splits = (18.0 * job.degree + 3.0) * 0x1p-100;
            }
            primeError = static_cast<float>((splits * sPrime + 2.0 * job.degree * job.search.stageError * job.search.largestCoefficient) *
                                            (1.0 + 1e-5) * kFloatRoundUp);
            tUnit = splits + job.search.stageError;
            ++deepBands;
          }
        }
        if (!deep && halves.split) {
          right = t;
          splitBernstein(right.data(), left.data(), n, lanes, lanes, halves.at);
        }
      }
      // A window too narrow to halve at a float is its own left half, with no right half: root.frag
      // searches the halves alone from degree 13, and an empty left half would drop its rays.
      // A deep band (primeError >= 0): windows 1, 2, 0 are the run, the rest's halves; its window
      // 0's texel says so (w > 0) even where that window is empty.
      const bool deepBand = primeError >= 0.0f;
      const Interval windows[kBandWindows] = {deepBand ? beyond : whole, split ? lower : whole, upper};
      const std::vector<double>* parts[kBandWindows] = {deepBand ? &far : &t, split ? &left : &t, &right};
      for (int i = 0; i < kBandWindows; ++i) {
        const std::size_t c = static_cast<std::size_t>(b * kBandWindows + i) * width + p;
        float* window = out.window.data() + c * 4;
        const bool used = rays && (deepBand ? !windows[i].empty() : i < 2 || split);
        window[0] = used ? static_cast<float>(windows[i].lo) : 2.0f;
        window[1] = used ? static_cast<float>(windows[i].hi) : -1.0f;
        window[2] = deepBand ? primeError : 0.0f;
        window[3] = deepBand ? 1e-37f : 0.0f;
        if (!used) continue;
        if (deepBand) {
          const std::vector<double>& x = i == 0 ? primeFar : i == 1 ? primeLeft : primeRight;
          float* tc = out.tPrimeBands.data() + c * n * kp * 4;
          for (int j = 0; j < n; ++j) {
            float* row = tc + static_cast<std::size_t>(j) * kp * 4;
            for (int k = 0; k < n; ++k) row[k] = static_cast<float>(x[static_cast<std::size_t>(k) * lanes + j]);
            std::fill(row + n, row + kp * 4, 0.0f);
          }
          window[3] = derivativeInV(*parts[i], n, lanes, rows.v1 - rows.v0,
                                    tUnit * bandScale,
                                    out.tVBands.data() + c * n * kp * 4, kp);
        }
        const std::vector<double>& x = *parts[i];
        float* tc = out.t.data() + c * n * kp * 4;
        float* sc = out.scale.data() + c * kp * 4;
        for (int j = 0; j < n; ++j) {
          float* row = tc + static_cast<std::size_t>(j) * kp * 4;
          for (int k = 0; k < n; ++k) row[k] = static_cast<float>(x[static_cast<std::size_t>(k) * lanes + j]);
          std::fill(row + n, row + kp * 4, 0.0f); // the padding (computeColumnBands leaves T unfilled)
          sc[j] = static_cast<float>(band[static_cast<std::size_t>(j)] * scaleFactor * (1.0 + 1e-12) * kFloatRoundUp);
          if (scaleInPadding(job.degree)) row[n] = sc[j];
        }
      }
    }
  }
  job.deepBands.fetch_add(deepBands);
}

} // namespace

std::vector<double> absoluteValues(const std::vector<double>& g) {
  std::vector<double> out(g.size());
  std::transform(g.begin(), g.end(), out.begin(), [](double v) { return std::fabs(v); });
  return out;
}

double ColumnBands::stageUnit(double stageError) const { return (15.0 * degree + 3.0) * 0x1p-53 + stageError; }

DeepSearchBound deepSearchBound(int degree, double stageError, double scale) {
  return {((18.0 * degree + 3.0) * 0x1p-53 + stageError) * scale, 3.0 * degree * 0x1p-53 * scale};
}

double extendedStageUnit(int degree, double stageError) { return (18.0 * degree + 3.0) * 0x1p-100 + stageError; }

double bandLeafWidth(const FrustumMap& map, int height, int bandRows) {
  const double pixel = (map.nearHalfHeight() + map.farHalfHeight()) / height; // at the middle depth
  return 0.25 * bandRows * pixel / (map.farDistance() - map.nearDistance());
}

BandHalves bandHalves(const Interval& whole) {
  BandHalves h;
  h.middle = static_cast<float>(0.5 * (whole.lo + whole.hi));
  h.split = whole.lo < h.middle && h.middle < whole.hi;
  h.at = h.split ? (h.middle - whole.lo) / (whole.hi - whole.lo) : 0.0;
  return h;
}

int defaultColumnBands(int height) { return std::clamp(height / 32, 1, 4); }

void computeColumnBands(const std::vector<double>& g, int degree, const std::vector<float>& clip, int width, int height,
                        int bands, int threads, ColumnBands& out, const BandDepthSearch& search) {
  const int d = degree, n = d + 1, kp = (n + 3) / 4;
  out.width = width;
  out.height = height;
  out.degree = d;
  out.bandRows = bandRowsOf(height, bands);
  out.bands = (height + out.bandRows - 1) / out.bandRows;
  out.texelsPerRow = kp;
  const std::size_t columns = static_cast<std::size_t>(out.bands) * kBandWindows * width;
  // T is written where a window is used, its padding included, and read nowhere else (root.frag
  // skips an empty window): not filled first, which was megabytes of stores a frame.
  out.t.resize(columns * n * kp * 4);
  out.scale.assign(columns * kp * 4, 0.0f);
  out.window.assign(columns * 4, 0.0f);
  out.tPrime.assign(static_cast<std::size_t>(width) * n * kp * 4, 0.0f);
  out.basis.assign(static_cast<std::size_t>(height) * n * 4, 0.0f);

  std::vector<Band> rowBands;
  std::vector<double> value(static_cast<std::size_t>(n)), slope(static_cast<std::size_t>(n));
  for (int b = 0; b < out.bands; ++b) {
    const int first = b * out.bandRows, last = std::min(height, first + out.bandRows) - 1;
    rowBands.push_back(restrictInV(g, search.leafWidth > 0.0 ? search.extended : nullptr, n, first, last, height));
    const Band& band = rowBands.back();
    const double length = band.v1 - band.v0;
    for (int q = first; q <= last; ++q) {
      const double local = ((q + 0.5) / height - band.v0) / length;
      bernsteinBasis(d, local, value.data());
      bernsteinDerivativeBasis(d, local, slope.data());
      for (int j = 0; j < n; ++j) {
        float* texel = out.basis.data() + (static_cast<std::size_t>(q) * n + j) * 4;
        texel[0] = static_cast<float>(value[static_cast<std::size_t>(j)]);
        texel[2] = static_cast<float>(slope[static_cast<std::size_t>(j)] / length);
      }
    }
  }

  std::vector<Interval> windows(static_cast<std::size_t>(out.bands) * width);
  for (int b = 0; b < out.bands; ++b) {
    const Band& rows = rowBands[static_cast<std::size_t>(b)];
    bandWindows(clip, width, rows.first, rows.last, windows.data() + static_cast<std::size_t>(b) * width);
  }
  if (search.leafWidth > 0.0) {
    out.tPrimeBands.resize(out.t.size());
    out.tVBands.resize(out.t.size());
  }
  std::atomic<int> deepBands{0};
  const Columns job{d,     width, search, g, absoluteValues(g), rowBands, makePixelBasis(width, d),
                    std::move(windows), out, deepBands};
  const auto run = [&job](int from, int to) { bandsOfColumns(job, from, to); };
  std::vector<std::thread> pool;
  threads = std::clamp(threads, 1, width);
  for (int i = 1; i < threads; ++i) pool.emplace_back(run, width * i / threads, width * (i + 1) / threads);
  run(0, width / threads);
  for (std::thread& th : pool) th.join();
  out.deepBands = deepBands.load();
}

} // namespace sc
