// The compiled tape evaluates every gallery formula like the tree it came from.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "support/gallery.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

namespace sc::expr {
namespace {

TEST(Tape, MatchesTreeOnTheGallery) {
  std::mt19937 rng(3);
  for (const Scene& s : test::loadGallery()) {
    const BoundFormula b = compileFormula(s.formula, s.parameterValues());
    const Tape tape(b.folded);
    std::uniform_real_distribution<double> u(-s.clip.radius, s.clip.radius);
    std::vector<double> xs(300), ys(300), zs(300), out(300);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      xs[i] = u(rng);
      ys[i] = u(rng);
      zs[i] = u(rng);
    }
    tape.evaluateBatch(xs.data(), ys.data(), zs.data(), out.data(), xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const double ref = evaluateTree(b.folded, xs[i], ys[i], zs[i]);
      // Powers are square-and-multiply on the tape and repeated products in the tree: the
      // two differ by rounding only.
      EXPECT_NEAR(out[i], ref, 1e-12 * (1.0 + std::fabs(ref))) << s.name;
      EXPECT_EQ(out[i], tape.evaluate(xs[i], ys[i], zs[i])) << s.name;
    }
  }
}

// gradientWithBound: the exact gradient lies within the bound, and the bound is double-double's
// size, not double's. Points and coefficients are dyadic, so the exact gradients are doubles.
TEST(Tape, GradientWithBoundHoldsTheExactGradient) {
  // (x^2+y^2+z^2-1)^3 - 5 x y z^2 at (3/8, 5/16, 7/32): f_x = 6 x s^2 - 5 y z^2 with
  // s = x^2+y^2+z^2-1, and so on; with X = 32 x etc. each is an integer over 2^25.
  const Tape t(compileFormula("(x^2+y^2+z^2-1)^3-5*x*y*z^2", {}).folded);
  const double point[3] = {12.0 / 32, 10.0 / 32, 7.0 / 32};
  const double S = 12.0 * 12 + 10.0 * 10 + 7.0 * 7 - 1024; // 1024 s
  const double exact[3] = {(6.0 * 12 * S * S - 5.0 * 10 * 49 * 1024) / 0x1p25,
                           (6.0 * 10 * S * S - 5.0 * 12 * 49 * 1024) / 0x1p25,
                           (6.0 * 7 * S * S - 10.0 * 12 * 10 * 7 * 1024) / 0x1p25};
  DoubleDouble g[3];
  double error[3];
  t.gradientWithBound(point, g, error);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(std::fabs((g[a].hi - exact[a]) + g[a].lo), error[a]) << a;
    EXPECT_LE(error[a], 1e-28 * (1.0 + std::fabs(exact[a]))) << a;
  }
  // Cancellation: (x + 1e8)^2 - x^2 - 2e8 x - 1e16 + x y z has the gradient (yz, xz, xy), but f_x
  // sums terms of 2e8: double-double's rounding of them (~1e-23) is within the bound, and counted.
  const Tape c(compileFormula("(x+100000000)^2-x^2-200000000*x-10000000000000000+x*y*z", {}).folded);
  const double q[3] = {0.75, -1.25, 0.5};
  c.gradientWithBound(q, g, error);
  const double exactC[3] = {q[1] * q[2], q[0] * q[2], q[0] * q[1]};
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(std::fabs((g[a].hi - exactC[a]) + g[a].lo), error[a]) << a;
    EXPECT_LE(error[a], 1e-14) << a;
  }
  EXPECT_GT(error[0], 4.0 * 0x1p-106 * 2e8); // f_x's terms of 2e8 are counted
}

TEST(Tape, SharesCommonSubexpressionsAndReusesSlots) {
  const BoundFormula b = compileFormula("(x^2+y^2)^3 + (x^2+y^2)^2 + (x^2+y^2)", {});
  const Tape tape(b.folded);
  // x^2, y^2, their sum, its square and cube: shared, so the tape is short.
  EXPECT_LE(tape.size(), 10u);
  EXPECT_LT(tape.slotCount(), tape.size());
  const double s = 0.3 * 0.3 + 0.4 * 0.4;
  EXPECT_NEAR(tape.evaluate(0.3, 0.4, 0), s * s * s + s * s + s, 1e-15);
}

// The measurement the core issue asks for: evaluations per second of the compiled formula.
TEST(Tape, EvaluationSpeedIsReported) {
  for (const char* name : {"17-barth-sextic", "40-sarti-dodecic"}) {
    const Scene s = loadScene(std::string(SURFCAST_ASSETS) + "/surfaces/" + name + ".toml");
    const BoundFormula b = compileFormula(s.formula, s.parameterValues());
    const Tape tape(b.folded);
    const std::size_t n = 1 << 16;
    std::vector<double> x(n, 0.3), y(n, -0.2), z(n, 0.7), out(n);
    const auto t0 = std::chrono::steady_clock::now();
    tape.evaluateBatch(x.data(), y.data(), z.data(), out.data(), n);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %zu instructions, %zu slots, %.1f ns per point\n", name, tape.size(), tape.slotCount(),
                1e9 * sec / n);
    EXPECT_TRUE(std::isfinite(out[0]));
  }
}

} // namespace
} // namespace sc::expr
