#include "core/expr/polynomial.h"

#include "core/expr/expand.h"
#include "core/expr/parser.h"
#include "core/number_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace sc::expr {

std::vector<std::string> parameterNames(const Tree& tree) {
  std::vector<std::string> names;
  std::set<std::string, std::less<>> seen;
  for (const Node& n : tree.nodes)
    if (n.kind == NodeKind::Parameter && seen.insert(n.name).second) names.push_back(n.name);
  return names;
}

namespace {

// Per node of the input tree: either a folded constant or a reference into the output tree.
struct Info {
  bool isConst = false;
  double value = 0.0;
  std::int64_t degree = 0;   // syntactic degree bound, saturating
  std::int32_t emitted = -1; // index in the folded tree when not constant
};

constexpr std::int64_t kDegreeSaturation = std::int64_t(1) << 40;

double applyFunction(Function f, double a) {
  switch (f) {
  case Function::Sqrt: return std::sqrt(a);
  case Function::Sin: return std::sin(a);
  case Function::Cos: return std::cos(a);
  case Function::Tan: return std::tan(a);
  case Function::Exp: return std::exp(a);
  case Function::Log: return std::log(a);
  case Function::Abs: return std::fabs(a);
  }
  return a;
}

FormulaError errorUnder(const Node& n, const std::string& what) {
  return FormulaError(what, n.spanBegin, n.spanEnd - n.spanBegin);
}

class Binder {
public:
  Binder(const Tree& in, const ParameterMap& params, std::int64_t budget)
      : m_in(in), m_params(params), m_budget(budget), m_info(in.nodes.size()) {
    m_out.source = in.source;
  }

  BoundFormula run() {
    checkParametersBound();
    for (std::size_t i = 0; i < m_in.nodes.size(); ++i) visit(static_cast<std::int32_t>(i));
    const Info& root = m_info[static_cast<std::size_t>(m_in.root)];
    const Node& rootNode = m_in[m_in.root];
    if (root.isConst) {
      if (root.value == 0.0)
        throw errorUnder(rootNode, "formula is identically zero: every point would be on the surface");
      throw errorUnder(rootNode, "formula has no x, y or z: it is a non-zero constant, so the surface is empty");
    }
    m_out.root = root.emitted;
    BoundFormula bound;
    bound.syntacticDegree = static_cast<int>(std::min<std::int64_t>(root.degree, 1 << 30));
    bound.folded = std::move(m_out);
    finishDegree(bound, rootNode);
    return bound;
  }

private:
  void checkParametersBound() {
    std::vector<std::string> missing;
    const Node* first = nullptr;
    for (const std::string& name : parameterNames(m_in)) {
      if (m_params.find(name) != m_params.end()) continue;
      missing.push_back(name);
      if (!first)
        for (const Node& n : m_in.nodes)
          if (n.kind == NodeKind::Parameter && n.name == name) {
            first = &n;
            break;
          }
    }
    if (missing.empty()) return;
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw FormulaError("parameter" + std::string(missing.size() > 1 ? "s " : " ") + list +
                           " without a value: give each with --param NAME=VALUE (or in the scene)",
                       first->column, first->length);
  }

  std::int32_t emit(Node n) {
    m_out.nodes.push_back(std::move(n));
    return static_cast<std::int32_t>(m_out.nodes.size() - 1);
  }

  // The folded tree's node for input node i (a Number node for a constant).
  std::int32_t ref(std::int32_t i) {
    const Info& info = m_info[static_cast<std::size_t>(i)];
    if (!info.isConst) return info.emitted;
    Node n = m_in[i];
    n.kind = NodeKind::Number;
    n.lhs = n.rhs = -1;
    n.value = info.value;
    return emit(std::move(n));
  }

  void setConst(std::int32_t i, double v) {
    const Node& n = m_in[i];
    if (!std::isfinite(v)) {
      const std::string what = std::isnan(v) ? "is not a number (NaN)" : "is infinite";
      throw errorUnder(n, "this value " + what + ": check the constants, parameters and divisions here");
    }
    Info& info = m_info[static_cast<std::size_t>(i)];
    info.isConst = true;
    info.value = v;
  }

  void visit(std::int32_t i) {
    const Node& n = m_in[i];
    const Info* a = n.lhs >= 0 ? &m_info[static_cast<std::size_t>(n.lhs)] : nullptr;
    const Info* b = n.rhs >= 0 ? &m_info[static_cast<std::size_t>(n.rhs)] : nullptr;
    switch (n.kind) {
    case NodeKind::Number:
    case NodeKind::Constant: return setConst(i, n.value);
    case NodeKind::Parameter: return setConst(i, parameterValue(n));
    case NodeKind::Variable: {
      Node v = n;
      m_info[static_cast<std::size_t>(i)].emitted = emit(std::move(v));
      m_info[static_cast<std::size_t>(i)].degree = 1;
      return;
    }
    case NodeKind::Call:
      if (!a->isConst)
        throw errorUnder(n,
                         std::string(functionName(n.function)) +
                             "() of an expression in x, y or z is not a polynomial: functions apply only to constants");
      return setConst(i, applyFunction(n.function, a->value));
    case NodeKind::Negate:
      if (a->isConst) return setConst(i, -a->value);
      return unaryOp(i, a->degree);
    case NodeKind::Add:
    case NodeKind::Sub:
      if (a->isConst && b->isConst)
        return setConst(i, n.kind == NodeKind::Add ? a->value + b->value : a->value - b->value);
      return binaryOp(i, std::max(a->degree, b->degree));
    case NodeKind::Mul:
      if (a->isConst && b->isConst) return setConst(i, a->value * b->value);
      return binaryOp(i, std::min(a->degree + b->degree, kDegreeSaturation));
    case NodeKind::Div:
      if (!b->isConst)
        throw errorUnder(m_in[n.rhs],
                         "division by an expression in x, y or z is not a polynomial: divide only by constants");
      if (b->value == 0.0) throw errorUnder(m_in[n.rhs], "division by zero");
      if (a->isConst) return setConst(i, a->value / b->value);
      return binaryOp(i, a->degree);
    case NodeKind::Pow: return power(i, *a, *b);
    }
  }

  double parameterValue(const Node& n) const {
    const double v = m_params.find(n.name)->second;
    if (!std::isfinite(v))
      throw FormulaError("parameter " + n.name + " has a non-finite value: give a finite number", n.column, n.length);
    return v;
  }

  void unaryOp(std::int32_t i, std::int64_t degree) {
    Node n = m_in[i];
    n.lhs = ref(n.lhs);
    Info& info = m_info[static_cast<std::size_t>(i)];
    info.degree = degree;
    info.emitted = emit(std::move(n));
  }

  void binaryOp(std::int32_t i, std::int64_t degree) {
    Node n = m_in[i];
    n.lhs = ref(n.lhs);
    n.rhs = ref(n.rhs);
    Info& info = m_info[static_cast<std::size_t>(i)];
    info.degree = degree;
    info.emitted = emit(std::move(n));
  }

  void power(std::int32_t i, const Info& base, const Info& exponent) {
    const Node& n = m_in[i];
    const Node& expNode = m_in[n.rhs];
    if (!exponent.isConst)
      throw errorUnder(expNode, "exponent contains x, y or z: exponents must be constant non-negative integers");
    if (base.isConst) return setConst(i, std::pow(base.value, exponent.value));
    const double e = exponent.value;
    if (e < 0 || e != std::floor(e))
      throw errorUnder(expNode,
                       "exponent " + exactDecimal(e) +
                           " on an expression in x, y or z: only non-negative integer exponents make a polynomial");
    if (e > kMaxExponent)
      throw errorUnder(expNode,
                       "exponent " + exactDecimal(e) + " too large: the degree limit is " + std::to_string(kMaxDegree));
    binaryOp(i, std::min(base.degree * static_cast<std::int64_t>(e), kDegreeSaturation));
  }

  void finishDegree(BoundFormula& bound, const Node& rootNode) {
    const auto tooHigh = [&](const std::string& which, std::int64_t d) {
      return errorUnder(rootNode, which + std::to_string(d) + " exceeds Surfcast's limit of " +
                                      std::to_string(kMaxDegree) + ": simplify the formula or lower its degree");
    };
    // Cancellation that brings a degree above twice the limit back under it is a contrived
    // formula; expanding one is costly and no help, so its bound is the answer.
    const bool worthExpanding = bound.syntacticDegree <= 2 * kMaxDegree;
    const ExpansionResult ex = worthExpanding ? expandDegree(bound.folded, m_budget) : ExpansionResult{};
    if (ex.complete) {
      if (ex.identicallyZero)
        throw errorUnder(rootNode, "formula is identically zero: every point would be on the surface");
      if (ex.degree == 0) throw errorUnder(rootNode, "formula simplifies to a non-zero constant: the surface is empty");
      bound.degree = ex.degree;
      bound.degreeExact = true;
      if (bound.degree > kMaxDegree) throw tooHigh("degree ", bound.degree);
      return;
    }
    // Too large to expand: fall back to the bound, which is exact for most formulas. A bound of 0
    // is a constant whatever the expansion would have found (P^0 of a P too large to expand).
    if (bound.syntacticDegree == 0)
      throw errorUnder(rootNode, "formula simplifies to a constant (its degree is 0): the surface is empty");
    bound.degree = bound.syntacticDegree;
    bound.degreeExact = false;
    if (bound.degree > kMaxDegree)
      throw errorUnder(rootNode, "degree bound " + std::to_string(bound.degree) + " exceeds Surfcast's limit of " +
                                     std::to_string(kMaxDegree) +
                                     " (the formula is too large to expand for its exact degree): expand or "
                                     "simplify it, e.g. with Singular's expand");
  }

  const Tree& m_in;
  const ParameterMap& m_params;
  std::int64_t m_budget;
  std::vector<Info> m_info;
  Tree m_out;
};

} // namespace

BoundFormula bindFormula(const Tree& tree, const ParameterMap& params, std::int64_t expansionBudget) {
  return Binder(tree, params, expansionBudget).run();
}

BoundFormula compileFormula(std::string_view source, const ParameterMap& params, std::int64_t expansionBudget) {
  return bindFormula(parse(source), params, expansionBudget);
}

double evaluateTree(const Tree& t, double x, double y, double z) {
  std::vector<double> v(t.nodes.size());
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const Node& n = t.nodes[i];
    const double a = n.lhs >= 0 ? v[static_cast<std::size_t>(n.lhs)] : 0.0;
    const double b = n.rhs >= 0 ? v[static_cast<std::size_t>(n.rhs)] : 0.0;
    switch (n.kind) {
    case NodeKind::Number: v[i] = n.value; break;
    case NodeKind::Variable: v[i] = n.variable == 0 ? x : (n.variable == 1 ? y : z); break;
    case NodeKind::Negate: v[i] = -a; break;
    case NodeKind::Add: v[i] = a + b; break;
    case NodeKind::Sub: v[i] = a - b; break;
    case NodeKind::Mul: v[i] = a * b; break;
    case NodeKind::Div: v[i] = a / b; break;
    case NodeKind::Pow: {
      // Integer power by repeated multiplication, as written (no pow() rounding differences).
      double r = 1.0;
      for (int k = 0; k < static_cast<int>(b); ++k) r *= a;
      v[i] = r;
      break;
    }
    default: v[i] = 0.0; break; // not present in a folded tree
    }
  }
  return v[static_cast<std::size_t>(t.root)];
}

std::string printFormula(const Tree& t) {
  std::vector<std::string> s(t.nodes.size());
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const Node& n = t.nodes[i];
    const std::string a = n.lhs >= 0 ? s[static_cast<std::size_t>(n.lhs)] : "";
    const std::string b = n.rhs >= 0 ? s[static_cast<std::size_t>(n.rhs)] : "";
    switch (n.kind) {
    case NodeKind::Number: s[i] = n.value < 0 ? "(" + exactDecimal(n.value) + ")" : exactDecimal(n.value); break;
    case NodeKind::Variable: s[i] = std::string(1, static_cast<char>('x' + n.variable)); break;
    case NodeKind::Parameter: s[i] = n.name; break;
    case NodeKind::Constant: s[i] = n.name; break;
    case NodeKind::Negate: s[i] = "(-" + a + ")"; break;
    case NodeKind::Add: s[i] = "(" + a + "+" + b + ")"; break;
    case NodeKind::Sub: s[i] = "(" + a + "-" + b + ")"; break;
    case NodeKind::Mul: s[i] = "(" + a + "*" + b + ")"; break;
    case NodeKind::Div: s[i] = "(" + a + "/" + b + ")"; break;
    case NodeKind::Pow: s[i] = "(" + a + "^" + b + ")"; break;
    case NodeKind::Call: s[i] = std::string(functionName(n.function)) + "(" + a + ")"; break;
    }
  }
  return t.root >= 0 ? s[static_cast<std::size_t>(t.root)] : "";
}

} // namespace sc::expr
