// The formula language: syntax, the polynomial rules, exact degrees, errors with columns, and
// a random-input fuzz loop (the parser must never crash or hang).
#include "core/expr/expand.h"
#include "core/expr/parser.h"
#include "core/expr/polynomial.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

namespace sc::expr {
namespace {

double eval(const std::string& f, double x, double y, double z, const ParameterMap& p = {}) {
  return evaluateTree(compileFormula(f, p).folded, x, y, z);
}

int degree(const std::string& f, const ParameterMap& p = {}) { return compileFormula(f, p).degree; }

// The error's column and message, for formulas that must fail.
FormulaError errorOf(const std::string& f, const ParameterMap& p = {}) {
  try {
    compileFormula(f, p);
  } catch (const FormulaError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << f;
  return FormulaError("none", 1);
}

TEST(Expr, NumbersAsUsersTypeThem) {
  EXPECT_DOUBLE_EQ(eval("2*x", 1, 0, 0), 2.0);
  EXPECT_DOUBLE_EQ(eval("0.5*x", 1, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(eval(".78*x", 1, 0, 0), 0.78);
  EXPECT_DOUBLE_EQ(eval("1e-3*x", 1, 0, 0), 1e-3);
  EXPECT_DOUBLE_EQ(eval("2.5E+2*x", 1, 0, 0), 250.0);
}

TEST(Expr, PrecedenceAndAssociativity) {
  EXPECT_DOUBLE_EQ(eval("1+2*x^2", 3, 0, 0), 19.0);
  EXPECT_DOUBLE_EQ(eval("-x^2", 3, 0, 0), -9.0);     // -(x^2), as in SURFER
  EXPECT_DOUBLE_EQ(eval("2^3^2*x", 1, 0, 0), 512.0); // right-associative
  EXPECT_DOUBLE_EQ(eval("x-y-z", 1, 2, 3), -4.0);    // left-associative
  EXPECT_DOUBLE_EQ(eval("x/2/2", 8, 0, 0), 2.0);
  EXPECT_DOUBLE_EQ(eval("(x+y)*(x-y)", 3, 2, 0), 5.0);
  EXPECT_DOUBLE_EQ(eval("x*-y", 3, 2, 0), -6.0);
}

TEST(Expr, CommentsWhitespaceConstantsFunctions) {
  EXPECT_DOUBLE_EQ(eval(" /* torus */ x \t+\n 1 /* end */", 1, 0, 0), 2.0);
  EXPECT_NEAR(eval("pi*x", 1, 0, 0), M_PI, 1e-15);
  EXPECT_NEAR(eval("PI*x", 1, 0, 0), M_PI, 1e-15);
  EXPECT_NEAR(eval("phi*x", 1, 0, 0), (1 + std::sqrt(5.0)) / 2, 1e-15);
  EXPECT_NEAR(eval("sqrt(2)*x + sin(0)+cos(0)+tan(0)+exp(0)+log(1)+abs(-3)", 1, 0, 0), std::sqrt(2.0) + 5, 1e-15);
  EXPECT_DOUBLE_EQ(eval("e*x", 2, 0, 0, {{"e", 3.0}}), 6.0); // e is a free parameter name
}

TEST(Expr, ParametersAreCollectedAndBound) {
  const Tree t = parse("a*x^2 + mu*y + R - a");
  EXPECT_EQ(parameterNames(t), (std::vector<std::string>{"a", "mu", "R"}));
  EXPECT_DOUBLE_EQ(eval("a*x^2 + mu*y + R", 2, 3, 0, {{"a", 0.5}, {"mu", 2}, {"R", 1}}), 9.0);
}

TEST(Expr, ExactDegreeNotTheSyntacticBound) {
  EXPECT_EQ(degree("x+x-2*x+y^2"), 2);
  EXPECT_EQ(degree("(x^2+1)^2-x^4"), 2);
  EXPECT_EQ(degree("(x+y)^3-(x^3+3*x^2*y+3*x*y^2+y^3)+z"), 1);
  EXPECT_EQ(degree("x^2+y^2+z^2-1"), 2);
  EXPECT_EQ(degree("(x^2+y^2+z^2)^20 + x"), 40);
  EXPECT_EQ(degree("a*x^3 + y", {{"a", 0.0}}), 1); // a parameter value can lower the degree
  EXPECT_EQ(degree("x^0*y"), 1);
  const BoundFormula b = compileFormula("(x^2+1)^2-x^4", {});
  EXPECT_EQ(b.syntacticDegree, 4);
  EXPECT_TRUE(b.degreeExact);
}

TEST(Expr, DegreeLimitIsReported) {
  EXPECT_EQ(degree("x^40+y"), 40);
  const FormulaError e = errorOf("x^41+y");
  EXPECT_NE(std::string(e.what()).find("limit of 40"), std::string::npos) << e.what();
  EXPECT_NE(std::string(errorOf("(x+y+z)^1000000").what()).find("too large"), std::string::npos);
  // Above the limit syntactically but not exactly: accepted.
  EXPECT_EQ(degree("(x^21+1)^2-x^42"), 21);
  // Far above the limit: rejected by its bound, without an expansion (a fuzzer found this one
  // taking 10 s under AddressSanitizer, and the expansion then called it identically zero).
  const std::string far = errorOf("(x^2+y^2+1)^210*(x^2+y^2)").what();
  EXPECT_NE(far.find("degree bound 422 exceeds"), std::string::npos) << far;
  EXPECT_NE(far.find("too large to expand for its exact degree"), std::string::npos) << far;
}

TEST(Expr, ExactZerosAddNoMagnitude) {
  // Issue 36: the second factor is exactly 1, but its cancelled terms kept magnitudes ~1e11,
  // and the product's x^39 (coefficient 40) was taken for rounding: degree 38, an empty picture.
  EXPECT_EQ(degree("((x+y+z+1)^40-(x+y+z)^40)*((x+y)^10-(y+x)^10+1)"), 39);
  EXPECT_EQ(degree("(x+y+z+1)^40-(x+y+z)^40"), 39);
  // An exact coefficient counts however small next to the others.
  EXPECT_EQ(degree("1e20*x^2+y^30-1"), 30);
  // Rounding cancellations still cancel (the coefficients are inexact there).
  EXPECT_EQ(degree("(sqrt(2)*x)^2-2*x^2+y"), 1);
  // 0.1*3 is folded to the double 0.30000000000000004: the x^3 coefficient is 2^-54 exactly,
  // and counts (a smaller degree than the formula's is the unsafe side).
  EXPECT_EQ(degree("0.1*3*x^3-0.3*x^3+y"), 3);
  EXPECT_EQ(degree("x/3*3*y^2-x*y^2+z"), 1);
}

TEST(Expr, ExpansionGivesUpWithinItsBudget) {
  // (x+y+z+1)^60 has 39,711 terms: squaring its ^32 part alone exceeds the budget, so the
  // expansion reports itself incomplete instead of running on.
  const std::string over = errorOf("(x+y+z+1)^60-(x+y+z+1)^60+x").what();
  EXPECT_NE(over.find("degree bound 60 exceeds"), std::string::npos) << over;
  // A dense degree-40 polynomial still fits.
  EXPECT_TRUE(sc::expr::expandDegree(compileFormula("(x+y+z+1)^40", {}).folded).complete);
  // Issue 36: bound 80, degree 39, ~10 million products: over the viewer's budget, within the
  // batch one (a render, the Python package), where it is drawn and not refused.
  const char* twice = "((x+y+z+1)^40-(x+y+z)^40)*((x+y+z+1)^40-(1+x+y+z)^40+1)";
  EXPECT_NE(std::string(errorOf(twice).what()).find("degree bound 80 exceeds"), std::string::npos);
  const sc::expr::BoundFormula b = compileFormula(twice, {}, sc::expr::kBatchExpansionBudget);
  EXPECT_EQ(b.degree, 39);
  EXPECT_TRUE(b.degreeExact);
}

struct ErrorCase {
  const char* formula;
  int column;
  const char* says;
};

TEST(Expr, ErrorsNameTheColumn) {
  const ErrorCase cases[] = {
      {"x^2+sinh(x)", 5, "unknown function 'sinh'"},
      {"x^0.5+y", 3, "only non-negative integer exponents"},
      {"x^(-1)+y", 3, "only non-negative integer exponents"},
      {"1/x", 3, "divide only by constants"},
      {"y/(x+1)", 3, "divide only by constants"},
      {"sqrt(x)+1", 1, "functions apply only to constants"},
      {"x^y", 3, "exponents must be constant"},
      {"(x+1", 1, "missing ')'"},
      {"x+1)", 4, "unbalanced ')'"},
      {"x^2+", 5, "missing operand"},
      {"x*", 3, "missing operand"},
      {"", 1, "empty formula"},
      {"   /* only a comment */ ", 1, "empty formula"},
      {"x+y/0", 5, "division by zero"},
      {"x+sqrt(-1)", 3, "not a number"},
      {"x+log(0)", 3, "infinite"},
      {"x-x", 1, "identically zero"},
      {"(x^2+1)^2-x^4-2*x^2-1", 1, "identically zero"},
      {"3", 1, "non-zero constant"},
      // P^0 of a P too large to expand (found by fuzz_formula): degree 0 is a constant.
      {"4*((x^3+y^27+z^2+z-1)^13^2+z-2-1)^0", 1, "simplifies to a constant (its degree is 0)"},
      {"2x", 2, "expected an operator"},
      {"x $ y", 3, "unexpected character"},
      {"x^2 /* open", 5, "unterminated comment"},
      {"x**2", 2, "'**' is not an operator"},
      {"sin", 1, "needs an argument"},
      {"()", 1, "empty parentheses"},
      {"x+1e999", 3, "out of range"},
  };
  for (const ErrorCase& c : cases) {
    const FormulaError e = errorOf(c.formula);
    EXPECT_EQ(e.column(), c.column) << c.formula << " -> " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.formula << " -> " << e.what();
  }
}

TEST(Expr, MissingParametersAreAllListed) {
  const FormulaError e = errorOf("a*x + b*y + a + c");
  EXPECT_EQ(e.column(), 1);
  EXPECT_NE(std::string(e.what()).find("a, b, c"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("--param"), std::string::npos);
  const FormulaError nan = errorOf("a*x", {{"a", std::nan("")}});
  EXPECT_NE(std::string(nan.what()).find("non-finite"), std::string::npos);
}

TEST(Expr, DescribeDrawsACaret) {
  const FormulaError e = errorOf("x^2+sinh(x)");
  const std::string d = e.describe("x^2+sinh(x)");
  EXPECT_EQ(d.substr(0, 11), "formula:1:5");
  EXPECT_NE(d.find("\n  x^2+sinh(x)\n      ^^^^"), std::string::npos) << d;
}

TEST(Expr, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '(') + "x" + std::string(100000, ')');
  EXPECT_NE(std::string(errorOf(deep).what()).find("nested too deeply"), std::string::npos);
  // A long flat chain is fine: every pass walks the node array, never recursing.
  std::string chain = "x";
  for (int i = 0; i < 20000; ++i) chain += "+x";
  EXPECT_EQ(degree(chain), 1);
}

TEST(Expr, PrintedFormulaParsesToTheSamePolynomial) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const char* f : {"x^2+y^2+z^2-1", "(x-y)^3*z/7-2*x", "-(x+2)^2*-y + 1e-3", "4*(x^2-y^2)*(y-z)^2-3"}) {
    const BoundFormula a = compileFormula(f, {});
    const BoundFormula b = compileFormula(printFormula(a.folded), {});
    EXPECT_EQ(a.degree, b.degree) << f;
    for (int i = 0; i < 20; ++i) {
      const double x = u(rng), y = u(rng), z = u(rng);
      EXPECT_NEAR(evaluateTree(a.folded, x, y, z), evaluateTree(b.folded, x, y, z), 1e-12) << f;
    }
  }
}

// Random strings over the formula alphabet: every one must either compile or throw
// FormulaError, quickly. (The libFuzzer target of the reliability issue goes further.)
TEST(Expr, RandomInputNeverCrashesOrHangs) {
  const std::string alphabet = "xyz+-*/^()  0123456789.eEabpi*/sqrtsin(cos)";
  std::mt19937 rng(12345);
  int compiled = 0, rejected = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 20000; ++i) {
    std::string s(std::uniform_int_distribution<int>(0, 40)(rng), ' ');
    for (char& c : s) c = alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
    try {
      const BoundFormula b = compileFormula(s, {{"a", 0.5}, {"b", 2}, {"e", 3}, {"i", 1}});
      EXPECT_GE(b.degree, 1);
      EXPECT_LE(b.degree, kMaxDegree);
      ++compiled;
    } catch (const FormulaError& e) {
      EXPECT_GE(e.column(), 1);
      EXPECT_LE(e.column(), static_cast<int>(s.size()) + 1) << s;
      ++rejected;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("random formulas: %d compiled, %d rejected, %.2f s\n", compiled, rejected, seconds);
  EXPECT_GT(compiled, 0);
  EXPECT_GT(rejected, 0);
}

} // namespace
} // namespace sc::expr

namespace sc::expr {
namespace {

// A random valid formula of bounded degree, as text.
std::string randomFormula(std::mt19937& rng, int depth) {
  std::uniform_int_distribution<int> pick(0, depth > 0 ? 7 : 2);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  char buf[64];
  switch (pick(rng)) {
  case 0: return std::string(1, "xyz"[std::uniform_int_distribution<int>(0, 2)(rng)]);
  case 1: std::snprintf(buf, sizeof buf, "%.3f", coef(rng)); return buf;
  case 2: return "a";
  case 3: return "(" + randomFormula(rng, depth - 1) + "+" + randomFormula(rng, depth - 1) + ")";
  case 4: return "(" + randomFormula(rng, depth - 1) + "-" + randomFormula(rng, depth - 1) + ")";
  case 5: return randomFormula(rng, depth - 1) + "*" + randomFormula(rng, depth - 1);
  case 6:
    return "(" + randomFormula(rng, depth - 1) + ")^" + std::to_string(std::uniform_int_distribution<int>(0, 2)(rng));
  default: return "-" + randomFormula(rng, depth - 1) + "/4";
  }
}

// The degree of t -> f(p + t v) from finite differences: the smallest k whose (k+1)-th
// difference vanishes relative to the values (an independent check of the expansion).
int degreeAlongLine(const Tree& folded, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double p[3] = {u(rng), u(rng), u(rng)}, v[3] = {u(rng), u(rng), u(rng)};
  std::vector<double> values;
  for (int i = 0; i <= 16; ++i) {
    const double t = 0.25 * i - 2.0;
    values.push_back(evaluateTree(folded, p[0] + t * v[0], p[1] + t * v[1], p[2] + t * v[2]));
  }
  double scale = 1e-300;
  for (double x : values) scale = std::max(scale, std::fabs(x));
  for (int k = 0; k < 16; ++k) {
    std::vector<double> d = values;
    for (int level = 0; level <= k; ++level)
      for (std::size_t i = 0; i + 1 < d.size() - level; ++i) d[i] = d[i + 1] - d[i];
    double worst = 0;
    for (std::size_t i = 0; i + k + 1 < d.size(); ++i) worst = std::max(worst, std::fabs(d[i]));
    if (worst <= 1e-9 * scale * std::pow(2.0, k)) return k;
  }
  return 16;
}

TEST(ExprProperty, ParsePrintParseKeepsThePolynomialAndItsDegree) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int checked = 0;
  for (int i = 0; i < 600; ++i) {
    const std::string text = randomFormula(rng, 4);
    BoundFormula a;
    try {
      a = compileFormula(text, {{"a", 0.75}});
    } catch (const FormulaError&) {
      continue; // constant or identically zero: not a surface
    }
    if (a.degree > 12) continue;
    const std::string printed = printFormula(parse(text));
    const BoundFormula b = compileFormula(printed, {{"a", 0.75}});
    EXPECT_EQ(a.degree, b.degree) << text << "\n" << printed;
    for (int k = 0; k < 8; ++k) {
      const double x = u(rng), y = u(rng), z = u(rng);
      const double fa = evaluateTree(a.folded, x, y, z), fb = evaluateTree(b.folded, x, y, z);
      EXPECT_NEAR(fa, fb, 1e-9 * (1.0 + std::fabs(fa))) << text << "\n" << printed;
    }
    // A generic line sees the full total degree.
    EXPECT_EQ(degreeAlongLine(a.folded, rng), a.degree) << text;
    ++checked;
  }
  std::printf("parse-print-parse: %d random formulas checked\n", checked);
  EXPECT_GT(checked, 200);
}

} // namespace
} // namespace sc::expr
