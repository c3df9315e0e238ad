// Bernstein basis, de Casteljau, Chebyshev nodes and the cached collocation inverses.
#include "core/bernstein.h"
#include "core/expr/polynomial.h"
#include "core/frustum_form.h"

#include <gtest/gtest.h>

#include <random>

namespace sc {
namespace {

TEST(Bernstein, PartitionOfUnityAndNonNegative) {
  for (int d = 0; d <= 40; ++d)
    for (double t : {0.0, 0.1, 0.5, 0.77, 1.0}) {
      std::vector<double> b(static_cast<std::size_t>(d + 1));
      bernsteinBasis(d, t, b.data());
      double sum = 0;
      for (double v : b) {
        EXPECT_GE(v, 0.0);
        sum += v;
      }
      EXPECT_NEAR(sum, 1.0, 1e-13) << d;
    }
}

// The O(d) Volk–Schumaker evaluation (used by both renderers' Newton steps and normals) against
// de Casteljau, all degrees, t across [0,1] including the ends: within a few ulps of the
// condition bound Σ |c_i| B_i(t).
TEST(Bernstein, VolkSchumakerMatchesDeCasteljau) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int d = 0; d <= 40; ++d)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> c(static_cast<std::size_t>(d + 1)), absC(c.size());
      for (std::size_t i = 0; i < c.size(); ++i) {
        c[i] = u(rng);
        absC[i] = std::fabs(c[i]);
      }
      for (double t : {0.0, 1e-9, 0.013, 0.25, 0.5, 0.61, 0.999, 1.0}) {
        const double bound = evaluateBernsteinDeCasteljau(absC.data(), d, t);
        const double error =
            std::fabs(evaluateBernstein(c.data(), d, t) - evaluateBernsteinDeCasteljau(c.data(), d, t));
        worst = std::max(worst, error / bound);
      }
    }
  EXPECT_LT(worst, 100 * 2.2e-16);
  std::printf("Volk-Schumaker vs de Casteljau, degrees 0..40: worst error %.2g of sum |c_i| B_i\n", worst);
}

TEST(Bernstein, EndpointsDerivativeAndSplit) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int d = 1; d <= 20; ++d) {
    std::vector<double> c(static_cast<std::size_t>(d + 1)), l(c.size()), r(c.size()), db(c.size());
    for (double& v : c) v = u(rng);
    EXPECT_DOUBLE_EQ(evaluateBernstein(c.data(), d, 0.0), c[0]);
    EXPECT_NEAR(evaluateBernstein(c.data(), d, 1.0), c[static_cast<std::size_t>(d)], 1e-15);
    const double t = 0.37, h = 1e-6;
    const double numeric = (evaluateBernstein(c.data(), d, t + h) - evaluateBernstein(c.data(), d, t - h)) / (2 * h);
    EXPECT_NEAR(evaluateBernsteinDerivative(c.data(), d, t), numeric, 1e-6);
    bernsteinDerivativeBasis(d, t, db.data());
    double viaBasis = 0;
    for (int i = 0; i <= d; ++i) viaBasis += c[static_cast<std::size_t>(i)] * db[static_cast<std::size_t>(i)];
    EXPECT_NEAR(viaBasis, numeric, 1e-6);
    deCasteljauSplit(c.data(), d, t, l.data(), r.data());
    for (double s : {0.0, 0.3, 0.9}) {
      EXPECT_NEAR(evaluateBernstein(l.data(), d, s), evaluateBernstein(c.data(), d, s * t), 1e-13);
      EXPECT_NEAR(evaluateBernstein(r.data(), d, s), evaluateBernstein(c.data(), d, t + s * (1 - t)), 1e-13);
    }
    std::vector<double> sub = c;
    restrictBernstein(sub.data(), d, 0.2, 0.6);
    EXPECT_NEAR(evaluateBernstein(sub.data(), d, 0.5), evaluateBernstein(c.data(), d, 0.4), 1e-13);
  }
}

TEST(Bernstein, ChebyshevNodesIncreaseInsideTheUnitInterval) {
  for (int d = 1; d <= 40; ++d)
    for (int p = 0; p <= d; ++p) {
      EXPECT_GT(chebyshevNode(d, p), 0.0);
      EXPECT_LT(chebyshevNode(d, p), 1.0);
      if (p > 0) {
        EXPECT_GT(chebyshevNode(d, p), chebyshevNode(d, p - 1));
      }
    }
}

// Ω^-1 Ω = I, with the residual computed in binary128 against Ω in binary128 (at the same
// double nodes), so that the test measures the stored inverse and not its own rounding. Bounds
// from the representation alone: rounding an exact inverse X to double moves each entry by at
// most u |X| (u = 2^-53), so |X̃ Ω - I| <= u |X| |Ω| <= u cond (Ω >= 0, rows of Ω summing to 1,
// cond = ||Ω||∞ ||Ω^-1||∞); in double-double (inverse + inverseLo) by 2^-104 cond. Measured:
// at most 0.6 u cond in double and 0.05 2^-104 cond in double-double, degrees 1..40 (at 40:
// 9e-7 and 4e-23, cond 9.9e11), so the bounds hold with no slack factor and still fail a
// double-double inverse that is only double-accurate by 1e9.
TEST(Collocation, InverseTimesOmegaIsIdentity) {
  using Quad = __float128;
  const auto absQ = [](Quad v) { return v < 0 ? -v : v; };
  for (int d = 1; d <= expr::kMaxDegree; ++d) {
    const Collocation& c = collocation(d);
    EXPECT_EQ(&c, &collocation(d)) << "cached once per degree";
    const int n = d + 1;
    // omega[i][p] = B_p(t_i) in binary128.
    std::vector<std::vector<Quad>> omega(static_cast<std::size_t>(n), std::vector<Quad>(static_cast<std::size_t>(n)));
    for (int i = 0; i < n; ++i) {
      const Quad t = chebyshevNode(d, i);
      for (int p = 0; p < n; ++p) {
        Quad b = 1;
        for (int k = 0; k < p; ++k) b = b * (d - k) / (k + 1) * t;
        for (int k = 0; k < d - p; ++k) b *= 1 - t;
        omega[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)] = b;
      }
    }
    double worstDouble = 0, worstDd = 0;
    for (int j = 0; j < n; ++j)
      for (int p = 0; p < n; ++p) {
        Quad hi = 0, dd = 0;
        for (int i = 0; i < n; ++i) {
          const std::size_t ji = static_cast<std::size_t>(j * n + i);
          const Quad b = omega[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)];
          hi += static_cast<Quad>(c.inverse[ji]) * b;
          dd += (static_cast<Quad>(c.inverse[ji]) + static_cast<Quad>(c.inverseLo[ji])) * b;
        }
        const Quad e = j == p ? 1 : 0;
        worstDouble = std::max(worstDouble, static_cast<double>(absQ(hi - e)));
        worstDd = std::max(worstDd, static_cast<double>(absQ(dd - e)));
      }
    EXPECT_LE(worstDouble, 0x1p-53 * c.condition) << "degree " << d;
    EXPECT_LE(worstDd, 0x1p-104 * c.condition) << "degree " << d;
    EXPECT_GT(c.condition, 1.0) << "degree " << d;
  }
}

} // namespace
} // namespace sc
