// Triple-double arithmetic (core/triple_double.h) and the triple-double mode products
// (core/triple_products.h) against exact integer arithmetic (FLINT's fmpz): every double is
// an integer times 2^-kShift for the magnitudes used here, so sums and products are exact.
//
// The bounds asserted, and why:
// - a ± b within 2^-150 (|a| + |b|), a b within 2^-150 |a b|, a / b within 2^-149 |a / b|: ~159
//   bits, less the few roundings of level-three terms and of the renormalization (each ~2^-159
//   of the result); measured (printed) ~2^-155.
// - The mode products, per output, within 3 times one stage's worst case 4 n^2 (n + 4) 2^-159
//   of Σ_pqr |X_ip| |X_jq| |X_kr| |T_pqr| (triple_products.cpp), and far below double-double's
//   2^-106 (a dropped or double-rounded term shows at ~2^-106).
#include "core/triple_double.h"
#include "core/triple_products.h"

#include <flint/fmpz.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace sc {
namespace {

constexpr int kShift = 1100; // doubles down to 2^-1000 and their low parts stay integers

// An owned fmpz.
struct Big {
  fmpz_t v;
  Big() { fmpz_init(v); }
  Big(const Big&) = delete;
  Big& operator=(const Big&) = delete;
  ~Big() { fmpz_clear(v); }
};

// x 2^(kShift + extra), exactly.
void fixedOf(double x, Big& out, int extra = 0) {
  int e = 0;
  const double m = std::frexp(x, &e); // x = m 2^e, |m| in [0.5, 1)
  fmpz_set_si(out.v, static_cast<slong>(std::ldexp(m, 53)));
  const int shift = e - 53 + kShift + extra;
  ASSERT_GE(shift, 0);
  fmpz_mul_2exp(out.v, out.v, static_cast<ulong>(shift));
}

void fixedOf(const TripleDouble& x, Big& out, int extra = 0) {
  Big part;
  fmpz_zero(out.v);
  for (double v : {x.x0, x.x1, x.x2}) {
    fixedOf(v, part, extra);
    fmpz_add(out.v, out.v, part.v);
  }
}

// |a - b| / |scale| as a double (both at the same fixed point).
double relative(const Big& a, const Big& b, const Big& scale) {
  Big diff;
  fmpz_sub(diff.v, a.v, b.v);
  fmpz_abs(diff.v, diff.v);
  slong ed = 0, es = 0;
  const double d = fmpz_get_d_2exp(&ed, diff.v), s = fmpz_get_d_2exp(&es, scale.v);
  return std::ldexp(std::fabs(d) / std::fabs(s), static_cast<int>(ed - es));
}

// A triple-double of random parts, normalized: |x0| in [2^-40, 2^40].
TripleDouble randomTriple(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-40, 40);
  const double x0 = std::ldexp(unit(rng), exponent(rng));
  return td::renormalize(x0, x0 * 0x1p-53 * unit(rng), x0 * 0x1p-106 * unit(rng), 0.0);
}

TEST(TripleDouble, SumsProductsAndQuotientsCarry150Bits) {
  std::mt19937_64 rng(35);
  double worstSum = 0.0, worstProduct = 0.0, worstQuotient = 0.0;
  Big a, b, exact, got, scale, t;
  for (int trial = 0; trial < 4000; ++trial) {
    const TripleDouble x = randomTriple(rng);
    // Every fourth pair cancels in its leading part: the sum then rests on the lower parts.
    const TripleDouble y = trial % 4 == 0 ? td::renormalize(-x.x0, x.x1 * 0.75, x.x2 * -3.0, 0.0) : randomTriple(rng);
    fixedOf(x, a);
    fixedOf(y, b);
    // The sum: exact = a + b, scale |a| + |b|.
    fmpz_add(exact.v, a.v, b.v);
    fixedOf(x + y, got);
    fmpz_abs(scale.v, a.v);
    fmpz_abs(t.v, b.v);
    fmpz_add(scale.v, scale.v, t.v);
    worstSum = std::max(worstSum, relative(got, exact, scale));
    // The product at twice the shift: exact = a b.
    fmpz_mul(exact.v, a.v, b.v);
    fixedOf(x * y, got, kShift);
    worstProduct = std::max(worstProduct, relative(got, exact, exact));
    if (fmpz_is_zero(b.v)) continue;
    // The quotient q: q b against a (at twice the shift), relative to |a|.
    const TripleDouble q = x / y;
    fixedOf(q, got);
    fmpz_mul(got.v, got.v, b.v);
    fixedOf(x, exact, kShift);
    worstQuotient = std::max(worstQuotient, relative(got, exact, exact));
  }
  std::printf("worst relative errors: sum %.3g (2^%.1f), product %.3g (2^%.1f), quotient %.3g (2^%.1f)\n", worstSum,
              std::log2(worstSum), worstProduct, std::log2(worstProduct), worstQuotient, std::log2(worstQuotient));
  EXPECT_LE(worstSum, 0x1p-150);
  EXPECT_LE(worstProduct, 0x1p-150);
  EXPECT_LE(worstQuotient, 0x1p-149);
}

TEST(TripleDouble, ModeProductsCarry150BitsOfTheAbsoluteSums) {
  // Degree 8 (n = 9: the vector loops' remainders run too) and 12, X with entries of mixed
  // signs and magnitudes as Ω^-1's are, T spanning 2^80 as F at a frustum's far corners does.
  for (const int n : {9, 13}) {
    std::mt19937_64 rng(static_cast<unsigned>(n));
    const std::size_t n3 = static_cast<std::size_t>(n) * n * n;
    std::vector<TripleDouble> x(static_cast<std::size_t>(n) * n);
    for (TripleDouble& v : x) v = randomTriple(rng);
    std::vector<TripleDouble> tensor(n3);
    for (TripleDouble& v : tensor) v = randomTriple(rng);
    TripleDoubles planes, scratch;
    planes.resize(n3);
    for (std::size_t i = 0; i < n3; ++i) planes.set(i, tensor[i]);
    tripleModeProducts(x, n, planes, scratch, 2);

    // Exact: the same three products on integers (each at kShift more), and on |.| for the scale.
    std::vector<Big> exact(n3), absolute(n3), next(n3), nextAbs(n3);
    std::vector<Big> xs(x.size()), xa(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      fixedOf(x[i], xs[i]);
      fmpz_abs(xa[i].v, xs[i].v);
    }
    for (std::size_t i = 0; i < n3; ++i) {
      fixedOf(tensor[i], exact[i]);
      fmpz_abs(absolute[i].v, exact[i].v);
    }
    Big t;
    const auto at = [n](int i, int j, int k) { return (static_cast<std::size_t>(i) * n + j) * n + k; };
    for (int axis = 0; axis < 3; ++axis) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            fmpz_zero(next[at(i, j, k)].v);
            fmpz_zero(nextAbs[at(i, j, k)].v);
            for (int s = 0; s < n; ++s) {
              const int row = axis == 0 ? i : axis == 1 ? j : k;
              const std::size_t from = axis == 0 ? at(s, j, k) : axis == 1 ? at(i, s, k) : at(i, j, s);
              const std::size_t xi = static_cast<std::size_t>(row) * n + s;
              fmpz_addmul(next[at(i, j, k)].v, xs[xi].v, exact[from].v);
              fmpz_addmul(nextAbs[at(i, j, k)].v, xa[xi].v, absolute[from].v);
            }
          }
      exact.swap(next);
      absolute.swap(nextAbs);
    }
    // The results are at 4 kShift; the planes' values at kShift, so 3 kShift more.
    double worst = 0.0;
    Big got;
    for (std::size_t i = 0; i < n3; ++i) {
      fixedOf(planes[i], got, 3 * kShift);
      worst = std::max(worst, relative(got, exact[i], absolute[i]));
    }
    const double bound = 3.0 * 4.0 * n * n * (n + 4.0) * 0x1p-159;
    std::printf("n = %d: worst error %.3g (2^%.1f) of the absolute sums, bound %.3g (2^%.1f)\n", n, worst,
                std::log2(worst), bound, std::log2(bound));
    EXPECT_LE(worst, bound) << "n = " << n;
  }
}

} // namespace
} // namespace sc
