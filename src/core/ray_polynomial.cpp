#include "core/ray_polynomial.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sc {
namespace {

constexpr int kMax = kMaxBernsteinDegree;
// One double-double operation's relative error (see the header).
constexpr double kEps = 0x1p-100;
// The error bounds are sums of non-negative doubles, each rounded: at most 2^-45 relative for
// sums of ~130 terms; scaling every bound by 1 + 2^-40 covers that rounding.
constexpr double kBoundRounding = 1.0 + 0x1p-40;

// C(n, k) for n <= kMax, exact: in double-double (C(64, 32) ~ 1.8e18 < 2^106) and, rounded,
// in double for the error bounds.
struct Binomials {
  std::array<std::array<DoubleDouble, kMax + 1>, kMax + 1> exact{};
  std::array<std::array<double, kMax + 1>, kMax + 1> approx{};
  Binomials() {
    std::array<std::uint64_t, kMax + 1> row{}; // C(64, 32) < 2^61
    row[0] = 1;
    for (int n = 0; n <= kMax; ++n) {
      if (n > 0)
        for (int k = n; k > 0; --k) row[static_cast<std::size_t>(k)] += row[static_cast<std::size_t>(k - 1)];
      for (int k = 0; k <= n; ++k) {
        const std::uint64_t v = row[static_cast<std::size_t>(k)];
        const double hi = static_cast<double>(v);
        // v − hi is exact in 64-bit integers (hi < 2^61).
        const auto hiInt = static_cast<std::uint64_t>(hi);
        const double lo = hiInt > v ? -static_cast<double>(hiInt - v) : static_cast<double>(v - hiInt);
        exact[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)] = dd::quickTwoSum(hi, lo);
        approx[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)] = hi;
      }
    }
  }
};

const Binomials& binomials() {
  static const Binomials table;
  return table;
}

double absDD(const DoubleDouble& v) { return std::fabs(v.hi + v.lo); }

} // namespace

RayPolynomialBuilder::RayPolynomialBuilder(const expr::Tape& tape) : m_tape(tape), m_slots(tape.slotCount()) {}

// h = f g (degrees add). The scaled coefficients f_i C(a, i) multiply as plain polynomials
// (a convolution); h_k is that sum divided by C(a + b, k).
bool RayPolynomialBuilder::multiply(const Poly& f, const Poly& g, Poly& h) const {
  const int a = f.degree, b = g.degree, m = a + b;
  if (m > kMax) return false;
  const Binomials& bin = binomials();
  std::array<DoubleDouble, kMax + 1> fs{}, gs{};
  std::array<double, kMax + 1> fa{}, fe{}, ga{}, ge{};
  for (int i = 0; i <= a; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    fs[ui] = f.c[ui] * bin.exact[static_cast<std::size_t>(a)][ui];
    fa[ui] = absDD(f.c[ui]) * bin.approx[static_cast<std::size_t>(a)][ui];
    fe[ui] = f.e[ui] * bin.approx[static_cast<std::size_t>(a)][ui];
  }
  for (int j = 0; j <= b; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    gs[uj] = g.c[uj] * bin.exact[static_cast<std::size_t>(b)][uj];
    ga[uj] = absDD(g.c[uj]) * bin.approx[static_cast<std::size_t>(b)][uj];
    ge[uj] = g.e[uj] * bin.approx[static_cast<std::size_t>(b)][uj];
  }
  h.degree = m;
  for (int k = 0; k <= m; ++k) {
    const int lo = std::max(0, k - b), hi = std::min(a, k);
    DoubleDouble sum;
    double carried = 0.0, size = 0.0;
    for (int i = lo; i <= hi; ++i) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(k - i);
      sum += fs[ui] * gs[uj];
      carried += fa[ui] * ge[uj] + fe[ui] * (ga[uj] + ge[uj]);
      size += fa[ui] * ga[uj];
    }
    const auto uk = static_cast<std::size_t>(k);
    const double terms = hi - lo + 1;
    h.c[uk] = sum / bin.exact[static_cast<std::size_t>(m)][uk];
    h.e[uk] = (carried + (terms + 4.0) * kEps * size) / bin.approx[static_cast<std::size_t>(m)][uk] * kBoundRounding;
  }
  return true;
}

const RayPolynomialBuilder::Poly& RayPolynomialBuilder::ones(int degree) {
  static const std::array<Poly, kMax + 1> table = [] {
    std::array<Poly, kMax + 1> t{};
    for (int m = 0; m <= kMax; ++m) {
      t[static_cast<std::size_t>(m)].degree = m;
      for (int j = 0; j <= m; ++j) t[static_cast<std::size_t>(m)].c[static_cast<std::size_t>(j)] = DoubleDouble(1.0);
    }
    return t;
  }();
  return table[static_cast<std::size_t>(degree)];
}

void RayPolynomialBuilder::copy(const Poly& from, Poly& to) {
  to.degree = from.degree;
  std::copy_n(from.c.begin(), from.degree + 1, to.c.begin());
  std::copy_n(from.e.begin(), from.degree + 1, to.e.begin());
}

// f raised to the given degree: the product with 1 = Σ B^(degree − a)_j.
bool RayPolynomialBuilder::elevate(const Poly& f, int degree, Poly& h) const {
  if (degree == f.degree) {
    copy(f, h);
    return true;
  }
  return multiply(f, ones(degree - f.degree), h);
}

// h = f ± g, both raised to the larger degree first.
bool RayPolynomialBuilder::combine(const Poly& f, const Poly& g, bool subtract, Poly& h) {
  const int m = std::max(f.degree, g.degree);
  if (!elevate(f, m, m_tmp) || !elevate(g, m, m_tmp2)) return false;
  h.degree = m;
  for (int k = 0; k <= m; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const DoubleDouble gk = subtract ? -m_tmp2.c[uk] : m_tmp2.c[uk];
    h.c[uk] = m_tmp.c[uk] + gk;
    const double carried = m_tmp.e[uk] + m_tmp2.e[uk];
    h.e[uk] = (carried + kEps * (absDD(m_tmp.c[uk]) + absDD(gk) + carried)) * kBoundRounding;
  }
  return true;
}

RayPolynomial RayPolynomialBuilder::build(const PointDD& a, const PointDD& b) {
  using expr::Op;
  RayPolynomial out;
  for (const expr::Instruction& ins : m_tape.code()) {
    const Poly& pa = m_slots[ins.a];
    const Poly& pb = m_slots[ins.b];
    // The result goes straight into its slot unless an operand lives there.
    const bool aliased = ins.out == ins.a || ins.out == ins.b;
    Poly& r = aliased ? m_result : m_slots[ins.out];
    bool ok = true;
    const auto linear = [&r](const DoubleDouble& from, const DoubleDouble& to) {
      r.degree = 1;
      r.c[0] = from;
      r.c[1] = to;
      r.e[0] = r.e[1] = 0.0;
    };
    switch (ins.op) {
    case Op::Const:
      r.degree = 0;
      r.c[0] = DoubleDouble(ins.value);
      r.e[0] = 0.0;
      break;
    case Op::X: linear(a.x, b.x); break;
    case Op::Y: linear(a.y, b.y); break;
    case Op::Z: linear(a.z, b.z); break;
    case Op::Neg:
      r.degree = pa.degree;
      for (int k = 0; k <= r.degree; ++k) {
        r.c[static_cast<std::size_t>(k)] = -pa.c[static_cast<std::size_t>(k)];
        r.e[static_cast<std::size_t>(k)] = pa.e[static_cast<std::size_t>(k)];
      }
      break;
    case Op::Add: ok = combine(pa, pb, false, r); break;
    case Op::Sub: ok = combine(pa, pb, true, r); break;
    case Op::Mul: ok = multiply(pa, pb, r); break;
    case Op::Div: {
      // Only by a constant: h = f / c, |f/c − f̂/ĉ| <= (e^f + |ĥ| e^c) / (|ĉ| − e^c), plus one rounding.
      const double c = absDD(pb.c[0]);
      ok = pb.degree == 0 && c > pb.e[0];
      if (!ok) break;
      r.degree = pa.degree;
      for (int k = 0; k <= r.degree; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        r.c[uk] = pa.c[uk] / pb.c[0];
        const double q = absDD(r.c[uk]);
        r.e[uk] = ((pa.e[uk] + q * pb.e[0]) / (c - pb.e[0]) * (1.0 + 0x1p-50) + kEps * q) * kBoundRounding;
      }
      break;
    }
    }
    if (!ok) return out;
    if (aliased) copy(m_result, m_slots[ins.out]);
  }
  if (m_tape.code().empty()) return out;
  const Poly& r = m_slots[m_tape.resultSlot()];
  out.degree = r.degree;
  for (int k = 0; k <= r.degree; ++k) {
    out.c[static_cast<std::size_t>(k)] = r.c[static_cast<std::size_t>(k)];
    out.bound = std::max(out.bound, r.e[static_cast<std::size_t>(k)]);
  }
  return out;
}

} // namespace sc
