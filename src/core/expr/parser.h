// Parsing formulas as SURFER, realsurf and surf users type them.
//
// Grammar (lowest precedence first; '^' is right-associative and binds tighter than unary
// minus, so -x^2 = -(x^2) and 2^3^2 = 2^9, as in SURFER):
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?
//   primary := number | identifier | identifier '(' expr ')' | '(' expr ')'
// Whitespace and /* comments */ are skipped. x, y, z are the variables; pi, PI and phi are
// constants; sqrt sin cos tan exp log abs are functions; every other identifier is a parameter.
//
// The parser only checks syntax. The rules that make a formula a polynomial (integer powers of
// x, y, z; no division by them; functions only of constants) depend on parameter values and are
// checked when the formula is bound (see polynomial.h).
#pragma once

#include "core/expr/ast.h"
#include "core/expr/error.h"

#include <string>
#include <string_view>

namespace sc::expr {

// Longest formula accepted and deepest nesting: both bound the work and the stack, so no input
// can exhaust either.
inline constexpr std::size_t kMaxFormulaLength = 1 << 20;
inline constexpr int kMaxNesting = 256;

// Throws FormulaError on any syntax error.
Tree parse(std::string_view source);

} // namespace sc::expr
