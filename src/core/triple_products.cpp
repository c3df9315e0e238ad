#include "core/triple_products.h"

#include "core/simd_clones.h"

#include <algorithm>
#include <thread>

namespace sc {
namespace {

// Veltkamp's halves: v = hi + lo exactly, each of at most 26 significant bits, so that products
// of halves are exact and Dekker's product below needs no splitting inside the loop.
inline void veltkamp(double v, double& hi, double& lo) {
  const double c = 134217729.0 * v; // 2^27 + 1
  hi = c - (c - v);
  lo = v - hi;
}

// The error of p = fl(a b), exactly (Dekker), from the halves of a and b.
inline double productError(double p, double ah, double al, double bh, double bl) {
  return ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

inline void twoSumInPlace(double& s, double t, double& e) {
  const double sum = s + t;
  const double bb = sum - s;
  e = (s - (sum - bb)) + (t - bb);
  s = sum;
}

// One entry of X (a row's coefficient for one input slice), with the halves of its two leading parts.
struct Coefficient {
  double m0, m1, m2, m0h, m0l, m1h, m1l;
};

// An input slice: its three parts and the halves of its first two.
struct Slice {
  const double *x0, *x1, *x2, *h0, *l0, *h1, *l1;
};

// s += m x over `count` lanes, s held as three accumulators s0 + s1 + s2 that may overlap:
// m x = p + (e + a + b) + third, where p + e = m0 x0, a = fl(m0 x1), b = fl(m1 x0) exactly split
// (their errors, and m0 x2 + m1 x1 + m2 x0, in `third`; m1 x2, m2 x1 and m2 x2, below 2^-150
// |m x|, dropped). p goes into s0 by a two-sum, its error and e, a, b into s1 by two-sums, and
// every error of those, with `third`, into s2 in plain double: s0 + s1 + s2 then differs from
// the exact sum only by the roundings in s2 and `third` and the dropped terms. The worst case:
// |s1| <= (n + 3) 2^-53 Σ|m x|, so each of s1's two-sum errors is within (n + 3) 2^-106 Σ|m x|,
// |s2| within 4 n (n + 4) 2^-106 Σ|m x|, and its n roundings within 4 n^2 (n + 4) 2^-159 Σ|m x|
// (n = 41: 2^-141); measured ~2^-155 (tests/triple_double_test.cpp, which asserts the worst case).
SC_SIMD_CLONES void accumulate(double* __restrict s0, double* __restrict s1, double* __restrict s2, Coefficient m,
                               Slice x, int count) {
  for (int c = 0; c < count; ++c) {
    const double p = m.m0 * x.x0[c];
    const double e = productError(p, m.m0h, m.m0l, x.h0[c], x.l0[c]);
    const double a = m.m0 * x.x1[c];
    const double ea = productError(a, m.m0h, m.m0l, x.h1[c], x.l1[c]);
    const double b = m.m1 * x.x0[c];
    const double eb = productError(b, m.m1h, m.m1l, x.h0[c], x.l0[c]);
    const double third = (ea + eb) + ((m.m0 * x.x2[c] + m.m1 * x.x1[c]) + m.m2 * x.x0[c]);
    double f0, g1, g2, g3, g4;
    double hi = s0[c], mid = s1[c];
    twoSumInPlace(hi, p, f0);
    twoSumInPlace(mid, f0, g1);
    twoSumInPlace(mid, e, g2);
    twoSumInPlace(mid, a, g3);
    twoSumInPlace(mid, b, g4);
    s0[c] = hi;
    s1[c] = mid;
    s2[c] += ((g1 + g2) + (g3 + g4)) + third;
  }
}

SC_SIMD_CLONES void renormalizeRow(double* __restrict s0, double* __restrict s1, double* __restrict s2, int count) {
  for (int c = 0; c < count; ++c) {
    const TripleDouble t = td::renormalize(s0[c], s1[c], s2[c], 0.0);
    s0[c] = t.x0;
    s1[c] = t.x1;
    s2[c] = t.x2;
  }
}

// Rows [first, last) stepping by `step` of out_i. = Σ_a X_ia in_a. over slices of `inner`
// entries (the product along the first index of an n x inner tensor).
void productRows(const std::vector<TripleDouble>& inverse, int n, int inner, const TripleDoubles& in,
                 const std::vector<double>& halves, TripleDoubles& out, int first, int step) {
  const std::size_t size = in.size();
  for (int i = first; i < n; i += step) {
    const std::size_t row = static_cast<std::size_t>(i) * inner;
    double *s0 = out.x0.data() + row, *s1 = out.x1.data() + row, *s2 = out.x2.data() + row;
    std::fill_n(s0, inner, 0.0);
    std::fill_n(s1, inner, 0.0);
    std::fill_n(s2, inner, 0.0);
    for (int a = 0; a < n; ++a) {
      const TripleDouble& x = inverse[static_cast<std::size_t>(i) * n + a];
      Coefficient m{x.x0, x.x1, x.x2, 0, 0, 0, 0};
      veltkamp(m.m0, m.m0h, m.m0l);
      veltkamp(m.m1, m.m1h, m.m1l);
      const std::size_t at = static_cast<std::size_t>(a) * inner;
      const Slice slice{in.x0.data() + at,          in.x1.data() + at,
                        in.x2.data() + at,          halves.data() + at,
                        halves.data() + size + at,  halves.data() + 2 * size + at,
                        halves.data() + 3 * size + at};
      accumulate(s0, s1, s2, m, slice, inner);
    }
    renormalizeRow(s0, s1, s2, inner);
  }
}

// The product along the first index on `threads` threads (rows interleaved: each costs the same).
void productAlongFirst(const std::vector<TripleDouble>& inverse, int n, const TripleDoubles& in, TripleDoubles& out,
                       std::vector<double>& halves, int threads) {
  const std::size_t size = in.size();
  const int inner = static_cast<int>(size / static_cast<std::size_t>(n));
  halves.resize(4 * size);
  for (std::size_t c = 0; c < size; ++c) {
    veltkamp(in.x0[c], halves[c], halves[size + c]);
    veltkamp(in.x1[c], halves[2 * size + c], halves[3 * size + c]);
  }
  out.resize(size);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] { productRows(inverse, n, inner, in, halves, out, t, threads); });
  productRows(inverse, n, inner, in, halves, out, 0, threads);
  for (std::thread& th : pool) th.join();
}

// dst[y inner + x] = src[x n + y]: the last index moved first (an inner x n transpose).
void lastFirst(const std::vector<double>& src, std::vector<double>& dst, int n) {
  const std::size_t inner = src.size() / static_cast<std::size_t>(n);
  dst.resize(src.size());
  for (std::size_t x = 0; x < inner; ++x)
    for (std::size_t y = 0; y < static_cast<std::size_t>(n); ++y) dst[y * inner + x] = src[x * n + y];
}

} // namespace

// (p, q, r) -> (r, p, q) -> (k, p, q) -> (q, k, p) -> (j, k, p) -> (p, j, k) -> (i, j, k): each
// product along the first index, whose slices of n^2 entries are contiguous (whole vectors).
// Why w first: a ray's coefficients c_k = Σ_ij B_i(u) B_j(v) g_ijk evaluate G in u and v, which
// does not amplify the errors the u and v products made (their interpolants are bounded by the
// Lebesgue constant), but Ω^-1 along w amplifies whatever error it is given. Taken first, the w
// product sees F itself; taken last (u, v, w), it amplified the earlier products' rounding
// (docs/benchmarks.md has ρ both ways).
void tripleModeProducts(const std::vector<TripleDouble>& inverse, int n, TripleDoubles& tensor,
                        TripleDoubles& scratch, int threads) {
  std::vector<double> halves;
  threads = std::max(1, std::min(threads, n));
  scratch.resize(tensor.size());
  for (int axis = 0; axis < 3; ++axis) {
    lastFirst(tensor.x0, scratch.x0, n);
    lastFirst(tensor.x1, scratch.x1, n);
    lastFirst(tensor.x2, scratch.x2, n);
    productAlongFirst(inverse, n, scratch, tensor, halves, threads);
  }
}

} // namespace sc
