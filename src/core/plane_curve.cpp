#include "core/plane_curve.h"

#include "core/expr/expand.h"
#include "core/expr/polynomial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace sc {
namespace {

struct Term {
  int i = 0, j = 0;      // x^i y^j
  double a = 0.0, e = 0.0; // its coefficient and a bound on the coefficient's own rounding
};

struct Curve {
  std::vector<Term> terms;
  int degree = 0;
};

// x^0 .. x^d, each by repeated multiplication (x^n rounds n + 1 times at most, in the evaluation's
// budget), once per point rather than once per term.
struct Powers {
  std::array<double, expr::kMaxDegree + 1> p{};
  Powers(double x, int d) {
    p[0] = 1.0;
    for (int k = 1; k <= d; ++k) p[static_cast<std::size_t>(k)] = p[static_cast<std::size_t>(k - 1)] * x;
  }
  double operator[](int n) const { return p[static_cast<std::size_t>(n)]; }
};

// A sum of terms a m with its magnitude Σ|a m| and the coefficients' own errors Σ e |m|.
struct Sum {
  double v = 0.0, magnitude = 0.0, own = 0.0;
  void add(const Term& t, double m) {
    v += t.a * m;
    magnitude += std::fabs(t.a * m);
    own += t.e * std::fabs(m);
  }
};

// f(x, y) and a bound on its computed value's error: each term's product rounds at most
// (degree + 2) times, the sum over the terms once per term; 1e-12 relative covers the
// rounding of the bound's own sums.
struct Value {
  double v = 0.0, error = 0.0;
};
Value evaluate(const Curve& f, double x, double y) {
  const Powers xs(x, f.degree), ys(y, f.degree);
  Sum sum;
  for (const Term& t : f.terms) sum.add(t, xs[t.i] * ys[t.j]);
  const double unit = 0x1p-53 * (f.degree + 2.0 + static_cast<double>(f.terms.size()));
  return {sum.v, (unit * sum.magnitude + sum.own) * (1.0 + 1e-12)};
}

// The bound on |f(p) − f(c)| over the square of half side r about c, by Taylor's theorem:
// |∇f(c) · d| + ½ |dᵀ H(ξ) d| <= (|f_x(c)| + |f_y(c)|) r + ½ (|f_xx| + 2 |f_xy| + |f_yy|) r², the
// gradient at c computed with its rounding bound, the second derivatives bounded over the box
// |x| <= |c_x| + r, |y| <= |c_y| + r term by term. (A first-order bound over the box alone was
// weak where the expanded coefficients cancel, as they do for a curve moved off the origin.)
double change(const Curve& f, double cx, double cy, double r) {
  const Powers xs(cx, f.degree), ys(cy, f.degree);
  const Powers mx(std::fabs(cx) + r, f.degree), my(std::fabs(cy) + r, f.degree);
  Sum gx, gy;
  double h = 0.0;
  for (const Term& t : f.terms) {
    const double a = std::fabs(t.a) + t.e;
    if (t.i > 0) gx.add(t, t.i * xs[t.i - 1] * ys[t.j]);
    if (t.j > 0) gy.add(t, t.j * xs[t.i] * ys[t.j - 1]);
    if (t.i > 1) h += a * t.i * (t.i - 1) * mx[t.i - 2] * my[t.j];
    if (t.i > 0 && t.j > 0) h += 2.0 * a * t.i * t.j * mx[t.i - 1] * my[t.j - 1];
    if (t.j > 1) h += a * t.j * (t.j - 1) * mx[t.i] * my[t.j - 2];
  }
  const double unit = 0x1p-53 * (f.degree + 3.0 + static_cast<double>(f.terms.size()));
  const double gradient = std::fabs(gx.v) + std::fabs(gy.v) + unit * (gx.magnitude + gy.magnitude) + gx.own + gy.own;
  return (gradient * r + 0.5 * h * r * r) * (1.0 + 1e-12);
}

int certainSign(const Value& v) { return v.v > v.error ? 1 : v.v < -v.error ? -1 : 0; }

enum class Decision { Empty, Ink, Open };

Decision decide(const Curve& f, double cx, double cy, double r, int depth) {
  const Value centre = evaluate(f, cx, cy);
  if (std::fabs(centre.v) - centre.error > change(f, cx, cy, r)) return Decision::Empty;
  int signs = certainSign(centre) != 0 ? 1 << (certainSign(centre) + 1) : 0;
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0}) {
      const int s = certainSign(evaluate(f, cx + sx * r, cy + sy * r));
      if (s != 0) signs |= 1 << (s + 1);
    }
  if ((signs & 1) && (signs & 4)) return Decision::Ink; // certain signs -1 and +1
  if (depth >= kCurveDepth) return Decision::Open;
  bool open = false;
  for (const double sx : {-0.5, 0.5})
    for (const double sy : {-0.5, 0.5}) {
      const Decision d = decide(f, cx + sx * r, cy + sy * r, 0.5 * r, depth + 1);
      if (d == Decision::Ink) return Decision::Ink;
      open = open || d == Decision::Open;
    }
  return open ? Decision::Open : Decision::Empty;
}

Curve curveOf(const expr::Tree& folded) {
  const expr::ExpansionResult ex = expr::expandDegree(folded, expr::kBatchExpansionBudget);
  if (!ex.complete) throw std::invalid_argument("the curve's polynomial is too large to expand");
  Curve f;
  f.degree = ex.degree;
  for (const auto& [key, m] : ex.terms) {
    const int i = static_cast<int>(key & 1023u), j = static_cast<int>(key >> 10 & 1023u),
              k = static_cast<int>(key >> 20 & 1023u);
    if (k > 0) throw std::invalid_argument("a curve is a polynomial in x and y; this one holds z");
    // The expansion's coefficient is within a small multiple of 2^-53 of its magnitude (expand.h).
    f.terms.push_back({i, j, m.coefficient, m.exact ? 0.0 : 1e-12 * m.magnitude});
  }
  return f;
}

} // namespace

CurveRaster rasterizePlaneCurve(const expr::Tree& folded, const PlaneView& view, int width, int height,
                                double curveWidth) {
  const Curve f = curveOf(folded);
  CurveRaster out;
  out.ink.assign(static_cast<std::size_t>(width) * height, 0);
  const double r = 0.5 * (M_PI / 4.0) * curveWidth * view.unit; // the header's band
  for (int q = 0; q < height; ++q)
    for (int p = 0; p < width; ++p) {
      const double cx = view.x0 + (p + 0.5) * view.unit, cy = view.y0 - (q + 0.5) * view.unit;
      const Decision d = decide(f, cx, cy, r, 0);
      out.ink[static_cast<std::size_t>(q) * width + p] = d != Decision::Empty;
      out.undecided += d == Decision::Open;
    }
  return out;
}

} // namespace sc
