// Banded columns: the certified float path's start, computed on the CPU in double
// (GpuRenderer::uploadBound, root.frag; shaders/README.md, "Certified float").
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
// starts from [w0, w1] instead of [0, 1]. At 256² the rays float leaves uncertain went from 42%
// to 6.8% at degree 20 (the compact formula), 1.1% to 0.03% at degree 12, 35% to 28% on Sarti.
//
// The bound on the double arithmetic here, beside the float contraction's (d + 4) u A_k: each
// split is d levels of (1 − t) a + t b, within 3 2^-53 of the same convex combination of |a|,
// |b| a level; two splits in v, the contraction with M ((d + 3) 2^-53, as before) and two in w
// give |T̂ − T| <= (12 d + 3) 2^-53 R_w R_v (Σ_i M_pi |g_ijk|), and, R being convex in k and
// positive, Σ_j N^b_qj of that is at most S = Σ_j N^b_qj m^b_j, m^b = R_v(max_k B_pjk): the
// scale texels below. The same S bounds the ray's scale, so it carries the CPU stage's error ρ
// too (FrustumForm::stageError): E_k = (d + 4) u A_k + ((12 d + 3) 2^-53 + ρ) S.
#pragma once

#include "core/frustum.h"

#include <vector>

namespace sc {

struct ColumnBands {
  int width = 0, height = 0, degree = 0;
  int bands = 0, bandRows = 0; // band b holds the image rows b bandRows .. (b + 1) bandRows − 1
  int texelsPerRow = 0;        // KP = ceil((d + 1) / 4): texels of four floats per row of T
  // T_pbjk rounded to float: float ((c (d + 1) + j) KP) 4 + k, c = b width + p (texel layout of
  // root.frag's uT); zeros where the window is empty.
  std::vector<float> t;
  // m^b_j rounded up: float (c KP) 4 + j (root.frag's uBound).
  std::vector<float> scale;
  // (w0, w1) of column-band c at floats 4c, 4c + 1: the union of its rays' clip intervals (the
  // restriction is to these values); (2, −1) where no ray of the band meets the clip volume.
  std::vector<float> window;
  // T'_pjk = Σ_i M'_pi g_ijk (∂/∂u, unrestricted, for the normal) rounded to float: float
  // ((p (d + 1) + j) KP) 4 + k (shade.frag's uTPrime): the column pass has nothing left to do.
  std::vector<float> tPrime;
  // Row q's local basis: float 4 (q (d + 1) + j) = N^b_qj, + 2 = d/dv N^b_qj (the global v's
  // derivative, for the normal), as the texels of uN.
  std::vector<float> basis;
  // ((12 d + 3) 2^-53 + ρ): the factor of S in E_k, before the caller's margin.
  double stageUnit(double stageError) const;
};

// Bands of about a height/8 rows each: finer bands decided little more (Sarti at 256²: 27.4%
// uncertain at 16 rows, 27.7% at 32) and cost the CPU (2 bands + 2) W (d + 1)^3 multiply-adds.
int defaultColumnBands(int height);

// Every pixel's clip interval (FrustumMap::clipInterval, in double) rounded to floats: floats
// 2 (q W + p) and 2 (q W + p) + 1, (2, −1) where the ray misses the clip volume. The certified
// programs take these, not their own in float: float's quadratic put a tanglecube ray's entry
// 5e-7 past its root (256², pixel (12, 166)), and the finder then missed, for certain, a root
// inside the clip volume.
void computeClipIntervals(const FrustumMap& map, int width, int height, std::vector<float>& out);

// Row q's clip intervals in double, out[p] = map.clipInterval((p + 0.5) / width, (q + 0.5) / height)
// bit for bit (empty where that is), over SIMD lanes for a clip sphere: the CPU renderer's rays
// (one call per pixel was 6% of a 512² Barth render).
void clipIntervalsOfRow(const FrustumMap& map, int width, int height, int q, Interval* out);

// The banded columns of a frustum form's G (FrustumForm::coefficients, degree d) for a width x
// height image with `bands` row bands, pixel p's u = (p + 0.5) / width, row q's
// v = (q + 0.5) / height, each window the union of its band's `clip` (computeClipIntervals);
// on up to `threads` threads.
void computeColumnBands(const std::vector<double>& g, int degree, const std::vector<float>& clip, int width, int height,
                        int bands, int threads, ColumnBands& out);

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

} // namespace sc
