#include "core/expr/expand.h"

#include <cmath>
#include <iterator>
#include <stdexcept>

namespace sc::expr {
namespace {

struct OverBudget {};

class Expander {
public:
  explicit Expander(std::int64_t budget) : m_budget(budget) {}

  Expansion constant(double v) {
    Expansion e;
    if (v != 0.0) e[monomialKey(0, 0, 0)] = {v, std::fabs(v), true};
    return e;
  }

  Expansion variable(int which) {
    Expansion e;
    e[monomialKey(which == 0, which == 1, which == 2)] = {1.0, 1.0, true};
    return e;
  }

  static Expansion negated(Expansion a) {
    for (auto& [k, m] : a) m.coefficient = -m.coefficient;
    return a;
  }

  static Expansion divided(Expansion a, double d) {
    for (auto& [k, m] : a) {
      const double q = m.coefficient / d;
      m.exact = m.exact && std::fma(q, d, -m.coefficient) == 0.0;
      m.coefficient = q;
      m.magnitude /= std::fabs(d);
    }
    return a;
  }

  static Expansion sum(Expansion a, const Expansion& b, double sign) {
    for (const auto& [k, m] : b) {
      Monomial& t = a[k];
      add(t, sign * m.coefficient, m.exact);
      t.magnitude += m.magnitude;
    }
    dropZeros(a);
    return a;
  }

  Expansion product(const Expansion& a, const Expansion& b) {
    m_budget -= static_cast<std::int64_t>(a.size()) * static_cast<std::int64_t>(b.size());
    if (m_budget < 0) throw OverBudget{};
    Expansion r;
    r.reserve(a.size() + b.size());
    for (const auto& [ka, ma] : a)
      for (const auto& [kb, mb] : b) {
        // Exponents per variable stay below 1024 (checked by the caller's degree bound).
        Monomial& t = r[ka + kb];
        const double p = ma.coefficient * mb.coefficient;
        add(t, p, ma.exact && mb.exact && std::fma(ma.coefficient, mb.coefficient, -p) == 0.0);
        t.magnitude += ma.magnitude * mb.magnitude;
      }
    dropZeros(r);
    return r;
  }

  // a^n by repeated squaring.
  Expansion power(const Expansion& a, int n) {
    Expansion result = constant(1.0);
    Expansion base = a;
    while (n > 0) {
      if (n & 1) result = product(result, base);
      n >>= 1;
      if (n > 0) base = product(base, base);
    }
    return result;
  }

private:
  // t.coefficient += v, exact where both were and the sum's rounding error (TwoSum) is 0.
  static void add(Monomial& t, double v, bool exact) {
    const double s = t.coefficient + v, vv = s - t.coefficient;
    const double error = (t.coefficient - (s - vv)) + (v - vv);
    t.exact = t.exact && exact && error == 0.0;
    t.coefficient = s;
  }
  // True zeros (exact and 0) are no terms at all.
  static void dropZeros(Expansion& e) {
    for (auto it = e.begin(); it != e.end();)
      it = it->second.exact && it->second.coefficient == 0.0 ? e.erase(it) : std::next(it);
  }

  std::int64_t m_budget;
};

// Syntactic per-node degree bound, so that no exponent can overflow a 10-bit key field.
std::vector<std::int64_t> degreeBounds(const Tree& t) {
  std::vector<std::int64_t> d(t.nodes.size(), 0);
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const Node& n = t.nodes[i];
    const std::int64_t a = n.lhs >= 0 ? d[static_cast<std::size_t>(n.lhs)] : 0;
    const std::int64_t b = n.rhs >= 0 ? d[static_cast<std::size_t>(n.rhs)] : 0;
    switch (n.kind) {
    case NodeKind::Variable: d[i] = 1; break;
    case NodeKind::Negate: d[i] = a; break;
    case NodeKind::Add:
    case NodeKind::Sub: d[i] = std::max(a, b); break;
    case NodeKind::Mul: d[i] = std::min<std::int64_t>(a + b, 1 << 30); break;
    case NodeKind::Div: d[i] = a; break;
    case NodeKind::Pow:
      d[i] = std::min<std::int64_t>(a * static_cast<std::int64_t>(t.nodes[static_cast<std::size_t>(n.rhs)].value),
                                    1 << 30);
      break;
    default: d[i] = 0; break;
    }
  }
  return d;
}

} // namespace

ExpansionResult expandDegree(const Tree& t, std::int64_t budget) {
  ExpansionResult result;
  const std::vector<std::int64_t> bounds = degreeBounds(t);
  if (t.root < 0 || bounds[static_cast<std::size_t>(t.root)] > 1023) return result;

  Expander ex(budget);
  std::vector<Expansion> v(t.nodes.size());
  // Each node is an operand exactly once, so its expansion is moved into its parent.
  const auto take = [&](std::int32_t i) { return std::move(v[static_cast<std::size_t>(i)]); };
  try {
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      const Node& n = t.nodes[i];
      switch (n.kind) {
      case NodeKind::Number: v[i] = ex.constant(n.value); break;
      case NodeKind::Variable: v[i] = ex.variable(n.variable); break;
      case NodeKind::Negate: v[i] = Expander::negated(take(n.lhs)); break;
      case NodeKind::Add: v[i] = Expander::sum(take(n.lhs), take(n.rhs), 1.0); break;
      case NodeKind::Sub: v[i] = Expander::sum(take(n.lhs), take(n.rhs), -1.0); break;
      case NodeKind::Mul: {
        const Expansion a = take(n.lhs);
        v[i] = ex.product(a, take(n.rhs));
        break;
      }
      case NodeKind::Div: {
        const double divisor = t.nodes[static_cast<std::size_t>(n.rhs)].value;
        v[i] = Expander::divided(take(n.lhs), divisor);
        break;
      }
      case NodeKind::Pow: {
        const int e = static_cast<int>(t.nodes[static_cast<std::size_t>(n.rhs)].value);
        v[i] = ex.power(take(n.lhs), e);
        break;
      }
      default: return result; // not a folded tree
      }
    }
  } catch (const OverBudget&) {
    return result;
  }

  Expansion& root = v[static_cast<std::size_t>(t.root)];
  double largest = 0.0;
  for (const auto& [k, m] : root) largest = std::max(largest, m.magnitude);
  for (const auto& [k, m] : root) {
    // An exact coefficient is a term (the zeros were dropped). An inexact one is zero when it
    // is within rounding of its own magnitude, or negligible next to the largest term (1e-15
    // relative can never change a rendered pixel).
    const double tol = std::max(kCancelTolerance * m.magnitude, 1e-15 * largest);
    if (!m.exact && std::fabs(m.coefficient) <= tol) continue;
    result.terms.emplace(k, m);
    result.degree = std::max(result.degree, monomialDegree(k));
  }
  result.complete = true;
  result.identicallyZero = result.terms.empty();
  return result;
}

} // namespace sc::expr
