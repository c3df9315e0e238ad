#include "core/expr/tape.h"

#include "core/portable.h"

#include <cmath>

#include <limits>
#include <map>
#include <tuple>

namespace sc::expr {
namespace {

// Single-assignment form first: one entry per distinct value, operands by entry index.
struct Ssa {
  Op op;
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  double value = 0.0;
};

class SsaBuilder {
public:
  std::uint32_t get(Op op, std::uint32_t a = 0, std::uint32_t b = 0, double value = 0.0) {
    // Commutative operations share regardless of operand order.
    if ((op == Op::Add || op == Op::Mul) && a > b) std::swap(a, b);
    const auto key = std::make_tuple(op, a, b, bitCast<std::uint64_t>(value));
    const auto it = m_index.find(key);
    if (it != m_index.end()) return it->second;
    m_code.push_back({op, a, b, value});
    const auto i = static_cast<std::uint32_t>(m_code.size() - 1);
    m_index.emplace(key, i);
    return i;
  }

  // base^n by square-and-multiply: ceil(log2 n) squarings plus one product per set bit.
  std::uint32_t power(std::uint32_t base, unsigned n) {
    if (n == 0) return get(Op::Const, 0, 0, 1.0);
    std::uint32_t result = std::numeric_limits<std::uint32_t>::max();
    while (true) {
      if (n & 1u) result = result == std::numeric_limits<std::uint32_t>::max() ? base : get(Op::Mul, result, base);
      n >>= 1;
      if (n == 0) return result;
      base = get(Op::Mul, base, base);
    }
  }

  std::vector<Ssa> m_code;

private:
  std::map<std::tuple<Op, std::uint32_t, std::uint32_t, std::uint64_t>, std::uint32_t> m_index;
};

bool hasOperands(Op op) { return op == Op::Neg || op == Op::Add || op == Op::Sub || op == Op::Mul || op == Op::Div; }
bool isBinary(Op op) { return op != Op::Neg && hasOperands(op); }

} // namespace

Tape::Tape(const Tree& t) {
  SsaBuilder ssa;
  std::vector<std::uint32_t> at(t.nodes.size());
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const Node& n = t.nodes[i];
    const std::uint32_t a = n.lhs >= 0 ? at[static_cast<std::size_t>(n.lhs)] : 0;
    const std::uint32_t b = n.rhs >= 0 ? at[static_cast<std::size_t>(n.rhs)] : 0;
    switch (n.kind) {
    case NodeKind::Number: at[i] = ssa.get(Op::Const, 0, 0, n.value); break;
    case NodeKind::Variable: at[i] = ssa.get(n.variable == 0 ? Op::X : n.variable == 1 ? Op::Y : Op::Z); break;
    case NodeKind::Negate: at[i] = ssa.get(Op::Neg, a); break;
    case NodeKind::Add: at[i] = ssa.get(Op::Add, a, b); break;
    case NodeKind::Sub: at[i] = ssa.get(Op::Sub, a, b); break;
    case NodeKind::Mul: at[i] = ssa.get(Op::Mul, a, b); break;
    case NodeKind::Div: at[i] = ssa.get(Op::Div, a, b); break;
    case NodeKind::Pow:
      at[i] = ssa.power(a, static_cast<unsigned>(t.nodes[static_cast<std::size_t>(n.rhs)].value));
      break;
    default: at[i] = ssa.get(Op::Const, 0, 0, 0.0); break; // not in a folded tree
    }
  }
  const std::uint32_t root = at[static_cast<std::size_t>(t.root)];

  // Keep only what the root needs (CSE and power chains can leave unused entries), then
  // allocate slots: a slot is free again after the last instruction that reads it.
  const std::size_t n = static_cast<std::size_t>(root) + 1;
  std::vector<bool> live(n, false);
  live[root] = true;
  for (std::size_t i = n; i-- > 0;)
    if (live[i] && hasOperands(ssa.m_code[i].op)) {
      live[ssa.m_code[i].a] = true;
      if (isBinary(ssa.m_code[i].op)) live[ssa.m_code[i].b] = true;
    }
  std::vector<std::size_t> lastUse(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (live[i] && hasOperands(ssa.m_code[i].op)) {
      lastUse[ssa.m_code[i].a] = i;
      if (isBinary(ssa.m_code[i].op)) lastUse[ssa.m_code[i].b] = i;
    }
  lastUse[root] = std::numeric_limits<std::size_t>::max();

  std::vector<std::uint32_t> slotOf(n, 0);
  std::vector<std::uint32_t> freeSlots;
  for (std::size_t i = 0; i < n; ++i) {
    if (!live[i]) continue;
    const Ssa& s = ssa.m_code[i];
    Instruction ins{s.op, 0, 0, 0, s.value};
    if (hasOperands(s.op)) {
      ins.a = slotOf[s.a];
      ins.b = isBinary(s.op) ? slotOf[s.b] : ins.a;
      // Operands dying here free their slots first: the batch loop is elementwise, so
      // writing the result over an operand is safe.
      if (lastUse[s.a] == i) freeSlots.push_back(ins.a);
      if (isBinary(s.op) && s.b != s.a && lastUse[s.b] == i) freeSlots.push_back(ins.b);
    }
    if (freeSlots.empty()) {
      ins.out = static_cast<std::uint32_t>(m_slots++);
    } else {
      ins.out = freeSlots.back();
      freeSlots.pop_back();
    }
    slotOf[i] = ins.out;
    m_code.push_back(ins);
  }
  m_result = slotOf[root];
}

double Tape::evaluate(double x, double y, double z) const {
  double out;
  evaluateBatch(&x, &y, &z, &out, 1);
  return out;
}

void Tape::evaluateBatch(const double* x, const double* y, const double* z, double* out, std::size_t count) const {
  run(x, y, z, out, count);
}

void Tape::evaluateBatch(const DoubleDouble* x, const DoubleDouble* y, const DoubleDouble* z, DoubleDouble* out,
                         std::size_t count) const {
  run(x, y, z, out, count);
}

void Tape::evaluateBatch(const TripleDouble* x, const TripleDouble* y, const TripleDouble* z, TripleDouble* out,
                         std::size_t count) const {
  run(x, y, z, out, count);
}

namespace {

// A double-double value and a bound on its distance from the exact one (a running error
// bound). The operations' own errors, relative to their operands' sizes |x| = |hi| + |lo|
// (Joldes, Muller and Popescu 2017, for these algorithms: addition 3 u^2 of the exact sum,
// which is at most |a| + |b|; multiplication 7 u^2; the division's three corrections well under
// 16 u^2), taken as 4, 8 and 16 u^2; each bound's own rounding covered by a factor 1 + 8u.
struct Bounded {
  DoubleDouble v;
  double e = 0.0;
  Bounded() = default;
  explicit Bounded(double c) : v(c) {}
  Bounded(DoubleDouble value, double error) : v(value), e(error) {}
};
constexpr double kU = 0x1p-53, kU2 = kU * kU, kRound = 1.0 + 8.0 * kU;
double size(DoubleDouble x) { return std::fabs(x.hi) + std::fabs(x.lo); }
Bounded operator-(const Bounded& a) { return {-a.v, a.e}; }
Bounded operator+(const Bounded& a, const Bounded& b) {
  return {a.v + b.v, (a.e + b.e + 4.0 * kU2 * (size(a.v) + size(b.v))) * kRound};
}
Bounded operator-(const Bounded& a, const Bounded& b) { return a + (-b); }
Bounded operator*(const Bounded& a, const Bounded& b) {
  const double sa = size(a.v), sb = size(b.v);
  return {a.v * b.v, (sa * b.e + sb * a.e + a.e * b.e + 8.0 * kU2 * sa * sb) * kRound};
}
Bounded operator/(const Bounded& a, const Bounded& b) {
  const double sa = size(a.v), sb = size(b.v);
  const DoubleDouble q = a.v / b.v;
  if (!(sb > b.e)) return {q, HUGE_VAL}; // the divisor may be 0
  return {q, ((a.e * sb + sa * b.e) / (sb * (sb - b.e)) + 16.0 * kU2 * size(q)) * kRound * kRound};
}

// A value with its three partial derivatives (forward mode): in double-double (Dual, the
// normals) or with its running error bound (BoundedDual, the singular points' proofs).
template <class Real> struct DualOf {
  Real v, d[3];
  DualOf() = default;
  explicit DualOf(double c) : v(c) {}
};
template <class Real> DualOf<Real> operator-(const DualOf<Real>& a) {
  DualOf<Real> r;
  r.v = -a.v;
  for (int i = 0; i < 3; ++i) r.d[i] = -a.d[i];
  return r;
}
template <class Real> DualOf<Real> operator+(const DualOf<Real>& a, const DualOf<Real>& b) {
  DualOf<Real> r;
  r.v = a.v + b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <class Real> DualOf<Real> operator-(const DualOf<Real>& a, const DualOf<Real>& b) { return a + (-b); }
template <class Real> DualOf<Real> operator*(const DualOf<Real>& a, const DualOf<Real>& b) {
  DualOf<Real> r;
  r.v = a.v * b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
template <class Real> DualOf<Real> operator/(const DualOf<Real>& a, const DualOf<Real>& b) {
  DualOf<Real> r;
  r.v = a.v / b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
  return r;
}
using Dual = DualOf<DoubleDouble>;
using BoundedDual = DualOf<Bounded>;

} // namespace

void Tape::evaluateWithGradient(const DoubleDouble point[3], DoubleDouble& value, DoubleDouble gradient[3]) const {
  Dual in[3];
  for (int a = 0; a < 3; ++a) {
    in[a].v = point[a];
    in[a].d[a] = DoubleDouble(1.0);
  }
  Dual out;
  run(&in[0], &in[1], &in[2], &out, 1);
  value = out.v;
  for (int a = 0; a < 3; ++a) gradient[a] = out.d[a];
}

void Tape::gradientWithBound(const double point[3], DoubleDouble gradient[3], double error[3]) const {
  BoundedDual in[3];
  for (int a = 0; a < 3; ++a) {
    in[a].v = Bounded(point[a]);
    in[a].d[a] = Bounded(1.0);
  }
  BoundedDual out;
  run(&in[0], &in[1], &in[2], &out, 1);
  for (int a = 0; a < 3; ++a) {
    gradient[a] = out.d[a].v;
    error[a] = out.d[a].e;
  }
}

template <class Real> void Tape::run(const Real* x, const Real* y, const Real* z, Real* out, std::size_t count) const {
  // Registers for a block of points, or for fewer where fewer are asked for (one point: the
  // normals' and the singular points' gradients, whose registers are 12 doubles a slot).
  const std::size_t block = std::max<std::size_t>(1, std::min(kBlock, count));
  std::vector<Real> regs(m_slots * block);
  for (std::size_t start = 0; start < count; start += block) {
    const std::size_t len = std::min(block, count - start);
    for (const Instruction& ins : m_code) {
      Real* r = regs.data() + ins.out * block;
      const Real* a = regs.data() + ins.a * block;
      const Real* b = regs.data() + ins.b * block;
      switch (ins.op) {
      case Op::Const:
        for (std::size_t k = 0; k < len; ++k) r[k] = Real(ins.value);
        break;
      case Op::X:
        for (std::size_t k = 0; k < len; ++k) r[k] = x[start + k];
        break;
      case Op::Y:
        for (std::size_t k = 0; k < len; ++k) r[k] = y[start + k];
        break;
      case Op::Z:
        for (std::size_t k = 0; k < len; ++k) r[k] = z[start + k];
        break;
      case Op::Neg:
        for (std::size_t k = 0; k < len; ++k) r[k] = -a[k];
        break;
      case Op::Add:
        for (std::size_t k = 0; k < len; ++k) r[k] = a[k] + b[k];
        break;
      case Op::Sub:
        for (std::size_t k = 0; k < len; ++k) r[k] = a[k] - b[k];
        break;
      case Op::Mul:
        for (std::size_t k = 0; k < len; ++k) r[k] = a[k] * b[k];
        break;
      case Op::Div:
        for (std::size_t k = 0; k < len; ++k) r[k] = a[k] / b[k];
        break;
      }
    }
    const Real* res = regs.data() + m_result * block;
    for (std::size_t k = 0; k < len; ++k) out[start + k] = res[k];
  }
}

} // namespace sc::expr
