// Banded columns: the certified float path's start, computed on the CPU in double
// (GpuRenderer::uploadCertifiedStart, root.frag; shaders/README.md, "Certified float").
//
// Pixel column p at u_p and a band of image rows [v0, v1] describe a bivariate polynomial in
// (v, w). Its Bernstein coefficients restricted to the band in v and, in w, to the window
// [w0, w1] that holds the clip interval of every ray of the band:
//   T_pbjk = R_w R_v (Σ_i M_pi g_ijk),   R: the de Casteljau restriction of an index to a
//                                         subinterval (two splits, convex weights);
// the GPU then takes the ray (p, q) of band b as c_k = Σ_j N^b_qj T_pbjk with the local basis
// N^b_qj = B_j((v_q − v0) / (v1 − v0)), on the local depth w' = (w − w0) / (w1 − w0).
// Why: float's rounding is relative to the coefficients it sums. Restricted, they are close to
// the values of g over the band and the window, so Σ_j N|T| is close to |c| where g is small
// (near the surface), and the GPU's own restriction of the ray to its clip interval, in float,
// starts from [w0, w1] instead of [0, 1] (shaders/README.md, "Certified float", has what it
// decides).
//
// The bound on the double arithmetic here, beside the float contraction's (d + 4) u A_k: each
// split is d levels of (1 − t) a + t b, within 3 2^-53 of the same convex combination of |a|,
// |b| a level; two splits in v, the contraction with M ((d + 3) 2^-53, as before) and two in w
// (three for the windows' halves, below) give |T̂ − T| <= (15 d + 3) 2^-53 R_w R_v (Σ_i M_pi
// |g_ijk|), and, R being convex in k and positive, Σ_j N^b_qj of that is at most
// S = Σ_j N^b_qj m^b_j, m^b = R_v(max_k B_pjk): the scale texels below. The same S bounds the
// ray's scale, so it carries the CPU stage's error ρ too (FrustumForm::stageError):
// E_k = (d + 4) u A_k + ((15 d + 3) 2^-53 + ρ) S (a deep band's windows: stageUnit).
#pragma once

#include "core/certified_bound.h"
#include "core/double_double.h"
#include "core/frustum.h"

#include <vector>

namespace sc {

// Each column and band has kBandWindows windows in w: 0 the whole [w0, w1], 1 and 2 its halves
// [w0, wm] and [wm, w1] (wm a float). Why the halves: where the float finder cannot decide a
// ray on the whole window, it is almost always float's conditioning, not the ray: near the
// clip sphere f is large (Endraß's octic: |f| ~ 1e4 at the ends of a central ray, 0.1 near its
// first root), and over the whole window the rounding of a split or an evaluation, ~4 d u
// Σ_k B_k(t)|c_k|, exceeds |r(w ± δ)|. Restricted in double to a half, the coefficients near
// the root are of the root's own size (the start bound E itself barely matters).
// root.frag tries the halves only where the whole window leaves a ray uncertain, and from
// degree 13 the halves alone (HALVES_FIRST: there the whole window's search took more steps
// than both halves').
inline constexpr int kBandWindows = 3;
// Zoomed in (deep bands, below), windows per column and band: the run that holds the band's
// surface, up to five past it whose lengths grow geometrically, and the farther half's two
// halves (windowsPast). The frame's layout has these where any band may be deep
// (ColumnBands::windowsPerBand), else kBandWindows.
inline constexpr int kDeepBandWindows = 8;

struct ColumnBands {
  int width = 0, height = 0, degree = 0;
  int bands = 0, bandRows = 0; // band b holds the image rows b bandRows .. (b + 1) bandRows − 1
  int texelsPerRow = 0;        // KP = ceil((d + 1) / 4): texels of four floats per row of T
  // Windows per band: kBandWindows, or kDeepBandWindows where some band's pieces are under
  // kDeepPiece of its window (root.frag's BAND_WINDOWS and DEEP_BANDS).
  int windowsPerBand = kBandWindows;
  // T_pbjk rounded to float: float ((c (d + 1) + j) KP) 4 + k, c = (b windowsPerBand + i) width + p
  // for window i (texel layout of root.frag's uT), its padding 0; where the window is empty,
  // whatever an earlier call left there (root.frag does not read it). Where
  // scaleInPadding(d), float ((c (d + 1) + j) KP) 4 + d + 1, the row's first padding, is m^b_j
  // (as `scale` holds it), so that root.frag's contraction sums S with the coefficients.
  std::vector<float> t;
  // m^b_j rounded up: float (c KP) 4 + j (root.frag's uBound), the same for a band's windows (a
  // restriction in w is convex and positive, so the band's S bounds each window's).
  std::vector<float> scale;
  // (w0, w1) of window c at floats 4c, 4c + 1: window 0 the union of the band's clip intervals
  // (the restriction is to these values); (2, −1) where no ray of the band meets the clip volume.
  // Window 0 too narrow to halve at a float (bandHalves' split false): window 1 is window 0, with
  // its T, and window 2 is (2, −1). Floats 4c + 2, 4c + 3: in a deep band's windows, e' (below)
  // and 1; else 0 and 0.
  std::vector<float> window;
  // A deep band's normals: T'_pbjk = R_w R_v (Σ_i M'_pi g_ijk) (∂/∂u, restricted as T is) in T's
  // layout, for the windows of deep bands only (root.frag's uBandTPrime; elsewhere whatever an
  // earlier call left). Why: the column's T' spans the whole depth, and zoomed in its float
  // rounding is many times ∂g/∂u near the surface. Its bound, beside the float contraction's
  // (d + 4) u A'_k: e' = (18 d + 3) 2^-53 max_j R_v(max_k Σ_i |M'_pi| |g_ijk|) + 2d ρ max|G|
  // (G's error through M', Σ_i |M'_pi| <= 2d), rounded up.
  std::vector<float> tPrimeBands;
  // And T^v (∂g/∂v, derivativeInV in column_bands.cpp), the same layout (root.frag's uBandTV); its
  // bound e^v in float 4c + 3 of `window` (0 outside deep bands).
  std::vector<float> tVBands;
  int deepBands = 0; // (column, band) pairs whose halves follow the surface
  // T'_pjk = Σ_i M'_pi g_ijk (∂/∂u, unrestricted, for the normal) rounded to float: float
  // ((p (d + 1) + j) KP) 4 + k (shade.frag's uTPrime): the column pass has nothing left to do.
  std::vector<float> tPrime;
  // Row q's local basis: float 4 (q (d + 1) + j) = N^b_qj, + 2 = d/dv N^b_qj (the global v's
  // derivative, for the normal), as the texels of uN.
  std::vector<float> basis;
  // ((15 d + 3) 2^-53 + ρ): the factor of S in E_k, before the caller's margin (the middle
  // split's halves take three splits in w, the whole window two). A deep band's windows take up
  // to four, (18 d + 3), or come from G in double-double (extendedStageUnit): their m^b_j come
  // multiplied by the ratio of their factor to this one.
  double stageUnit(double stageError) const;
};

// The units of a ray's start bound from the banded columns, E_k = contraction A_k + stage S
// (root.frag's uBoundUnit; shaders/README.md, "Certified float"): contraction = (d + 4) u
// (1 + 1e-5), the float contraction of T with N, its rounding (d + 3) u, and the float sums of A_k
// and S; stage = ((15 d + 3) 2^-53 + ρ)(1 + 1e-5), ColumnBands::stageUnit: T's double
// arithmetic and G's own error ρ, relative to the ray's scale, which S bounds. u: the working
// precision's unit roundoff. GpuRenderer uploads these; tests/column_bands_test.cpp checks them
// against T's float contraction from a G carrying an error of ρ.
BoundUnits bandBoundUnits(int degree, double unit, double stageError);

// Four bands from 128 rows on (at least 32 rows each; one band below 64 rows): with the windows'
// halves the v restriction counts too (four bands of 32 rows left a hundredth of the uncertain
// rays one band of 128 left). The CPU's
// work is (2 bands + 2) W (d + 1)^3 multiply-adds, and 3 bands W (d + 1) d² for the windows.
int defaultColumnBands(int height);
// The rows of each of `bands` bands of an image `height` rows high (the last may have fewer).
inline int bandRowsOf(int height, int bands) { return (height + bands - 1) / bands; }

// Whether a row of d + 1 coefficients leaves a float of padding in its last texel of four
// (lib/contract.glsl's SCALE_IN_T): there T carries the row's scale m^b_j.
inline bool scaleInPadding(int degree) { return (degree + 1) % 4 != 0; }

// Every pixel's clip interval (FrustumMap::clipInterval, in double) rounded to floats: floats
// 2 (q W + p) and 2 (q W + p) + 1, (2, −1) where the ray misses the clip volume. The certified
// programs take these, not their own in float: float's quadratic put a tanglecube ray's entry
// 5e-7 past its root (256², pixel (12, 166)), and the finder then missed, for certain, a root
// inside the clip volume.
void computeClipIntervals(const FrustumMap& map, int width, int height, std::vector<float>& out);

// Row q's clip intervals in double, out[p] = map.clipInterval((p + 0.5) / width, (q + 0.5) / height)
// bit for bit (empty where that is), over SIMD lanes for a clip sphere: the CPU renderer's rays
// (one call per pixel was a visible share of a CPU render).
void clipIntervalsOfRow(const FrustumMap& map, int width, int height, int q, Interval* out);

// Deep bands (zoomed in: a band's window many times longer than the band is high). There f's
// scale over the window dwarfs its scale near the surface, and halves at the middle leave the
// roots in float's rounding of the far end's values. So the halves are chosen by the surface:
// the band's T is bisected in w on the CPU in double, pieces whose coefficients all have one
// sign beyond their error bound dropped (certainly no root of any ray of the band there), down
// to pieces of `leafWidth` (in w); the first run of pieces that may hold a root, [A, B] (floats,
// outward), is the left half, [B, w1] the right, and [w0, A) holds no root of any ray of the
// band, for certain. A band whose every piece is dropped has no root: its windows are empty.
// Each half is T restricted in w in double, as the middle split's are, so they carry the same
// kind of bound (with one split more: stageUnit). leafWidth 0: never (the middle split only).
// Where G comes in double-double too (`extended`, FrustumForm::extendedCoefficients), a deep
// band's windows restrict it in double-double (and from kHalvesInDoubleDoubleFrom every band's):
// G rounded to double and the double splits put 3 2^-53 S a level into T, and zoomed in 10^6
// that is the size of the values near a node (Cayley's cubic: ~1e-13 against ~1e-12); in
// double-double the level is within 2^-100 S, and G's own error ρ S (~1e-26 S on the gallery) is
// the floor. The search still runs in double.
struct BandDepthSearch {
  double stageError = 0.0; // ρ (FrustumForm::stageError): the bound on G's own error, relative to S
  double leafWidth = 0.0;  // the pieces' width in w (bandLeafWidth)
  double largestCoefficient = 0.0; // max|G| (FrustumForm::largestCoefficient): G's error in e'
  const std::vector<DoubleDouble>* extended = nullptr; // G in double-double, or none
};

// The deep search's bounds on a band's T in double (firstRun's e0 and de, S the band's scale
// max_j m^b_j): e0 = ((18 d + 3) 2^-53 + ρ) S on T as the search gets it (G's error ρ S, the
// contraction with M and two splits in v and two in w, with one split's 3 d 2^-53 S to spare), and
// de = 3 d 2^-53 S more for each split of the search. A piece is dropped only where every
// coefficient has one sign beyond e0 + de depth: then no polynomial within the bound of T, the
// exact one among them, vanishes on it (tests/column_bands_test.cpp, DeepSearch*).
struct DeepSearchBound {
  double e0 = 0.0, perSplit = 0.0;
};
DeepSearchBound deepSearchBound(int degree, double stageError, double scale);
// The same for the search again in double-double (where the double search's run is full): e0 =
// ((18 d + 3) 2^-100 + ρ) S (extendedStageUnit: G's error ρ S and the splits in v and w, each
// level within 2^-100 S) and 3 d 2^-100 S a split of the search.
DeepSearchBound extendedSearchBound(int degree, double stageError, double scale);

// The factor of S in a deep band's E_k where its windows come from G in double-double (root.frag
// takes the same stageUnit for every window, so their scales m^b_j come multiplied by this over it).
double extendedStageUnit(int degree, double stageError);

// A band's height in the world over 4, in w: the scale at which the surface's first roots
// across a band differ in depth (a cone's two sheets at a node, seen through the band), so that
// a run of a few pieces holds them.
double bandLeafWidth(const FrustumMap& map, int height, int bandRows);

// The banded columns of a frustum form's G (FrustumForm::coefficients, degree d) for a width x
// height image with `bands` row bands, pixel p's u = (p + 0.5) / width, row q's
// v = (q + 0.5) / height, each window the union of its band's `clip` (computeClipIntervals);
// on up to `threads` threads.
void computeColumnBands(const std::vector<double>& g, int degree, const std::vector<float>& clip, int width, int height,
                        int bands, int threads, ColumnBands& out, const BandDepthSearch& search = {});

// |g| element-wise: the tensor whose contractions bound those of g's rounding (here and in
// GpuRenderer's unbanded bounds).
std::vector<double> absoluteValues(const std::vector<double>& g);

// A non-negative double times this, rounded to the nearest float, is not below the double
// (rounding is within 2^-24 relative): a bound rounded to float stays a bound.
inline constexpr double kFloatRoundUp = 1.0 + 0x1p-23;

// Restricts the degree n − 1 Bernstein polynomial with coefficients x[0], x[s], .., x[(n−1) s]
// to [a, b] ⊆ [0, 1], in place; `count` such polynomials at x + r (r < count) side by side (SIMD
// lanes). Returns the left end the result is exact for, fl(a / b) b (within an ulp of a).
double restrictBernstein(double* x, int n, int s, int count, double a, double b);

// Splits x as restrictBernstein lays it out at t: x becomes the part on [t, 1], `left` (same
// layout) the part on [0, t]. One triangle for both.
void splitBernstein(double* x, double* left, int n, int s, int count, double t);

// From this degree the windows of a band that is not deep come from G in double-double too
// (where the caller gives it: BandDepthSearch::extended), as a deep band's do: T by M_p in
// double-double, restricted to the whole window and split at the middle, so the S term of E_k is
// extendedStageUnit's ((18 d + 3) 2^-100 + ρ) S, not stageUnit's ((15 d + 3) 2^-53 + ρ) S. Why:
// S, the column's max_k Σ_i M_pi |g_ijk| over the band, is the frustum's far corners' scale
// (5e11 at degree 36 in the compact formula's default view, |f| ~ 1 at the surface), and in
// double that term was 0.03, above |r(w ± δ)| at a face's first root: 40% of the rays went to
// the CPU. ρ S (1e-17 S at degree 36) is then the floor. Below 32 double leaves at most ~1% of
// those rays to the CPU, and the double-double contraction cost 40-50% more a frame at 128²
// (docs/benchmarks.md, "High degrees: the halves in double-double").
inline constexpr int kHalvesInDoubleDoubleFrom = 32;
bool halvesInDoubleDouble(int degree);

// A band window's halves: [lo, middle] and [middle, hi], middle a float (root.frag's windows are
// floats), split from the whole window's T at `at` = (middle − lo) / (hi − lo) in double (so they
// describe r on [lo, lo + at (hi − lo)] and the rest: within an ulp of a double of the windows).
// split: false where the window is too narrow to halve.
struct BandHalves {
  double middle = 0.0, at = 0.0;
  bool split = false;
};
BandHalves bandHalves(const Interval& whole);

} // namespace sc
