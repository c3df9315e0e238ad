// The formula language's syntax tree.
//
// A formula is parsed once into an arena of nodes (children by index, never by pointer), so a
// tree can be copied, compared and walked without recursion limits of its own. Every node keeps
// the columns it came from, so later passes (binding parameters, checking the polynomial rules,
// computing the degree) can point at the offending text with a caret.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sc::expr {

enum class NodeKind : std::uint8_t {
  Number,    // literal constant (value)
  Variable,  // x, y or z (variable = 0, 1, 2)
  Parameter, // named parameter (name), bound to a value later
  Constant,  // pi, phi (value holds the constant)
  Negate,    // -a
  Add,       // a + b
  Sub,       // a - b
  Mul,       // a * b
  Div,       // a / b
  Pow,       // a ^ b
  Call,      // name(a): sqrt sin cos tan exp log abs
};

enum class Function : std::uint8_t { Sqrt, Sin, Cos, Tan, Exp, Log, Abs };

// Columns are 1-based; [column, column + length) is the node's own text (the operator for a
// binary node, the whole literal for a leaf, the name for a call).
struct Node {
  NodeKind kind = NodeKind::Number;
  std::int32_t lhs = -1; // first operand (or only operand)
  std::int32_t rhs = -1; // second operand
  double value = 0.0;
  int variable = 0;
  Function function = Function::Sqrt;
  std::string name;
  int column = 1;
  int length = 1;
  int spanBegin = 1; // columns of the whole subexpression, for carets under it
  int spanEnd = 2;
};

struct Tree {
  std::vector<Node> nodes;
  std::int32_t root = -1;
  std::string source; // the formula as typed, for error messages

  const Node& operator[](std::int32_t i) const { return nodes[static_cast<std::size_t>(i)]; }
};

const char* functionName(Function f);

} // namespace sc::expr
