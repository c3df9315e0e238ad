// Binding a parsed formula to parameter values and checking that it is a polynomial.
//
// Binding folds every subexpression free of x, y, z into one number (parameters, constants,
// functions, powers of constants), so what remains is a tree of + - * /, integer powers,
// x, y, z and numbers: a polynomial written the way the user wrote it. The rules (SURFER's):
//   - functions sqrt sin cos tan exp log abs only of constants;
//   - a ^ b with b constant, and a non-negative integer where a contains x, y or z;
//   - a / b with b constant and non-zero;
//   - every constant finite.
// The exact total degree is computed by expanding the folded tree into monomials (see
// expand.h): x+x-2*x+y^2 is degree 2 and (x^2+1)^2-x^4 is degree 2, not 4.
#pragma once

#include "core/expr/ast.h"
#include "core/expr/error.h"
#include "core/expr/expand.h"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sc::expr {

using ParameterMap = std::map<std::string, double, std::less<>>;

// Highest degree Surfcast renders (the frustum form needs (d+1)^3 samples and the Bernstein
// collocation matrix of degree d; see tests/frustum_form_test.cpp for the accuracy it reaches).
inline constexpr int kMaxDegree = 40;
// Largest integer exponent accepted on x, y, z: keeps degree arithmetic and expansion bounded.
inline constexpr int kMaxExponent = 4096;

// Parameters in order of first appearance, each once.
std::vector<std::string> parameterNames(const Tree& tree);

struct BoundFormula {
  Tree folded;             // constants folded; only Number Variable Negate Add Sub Mul Div Pow
  int syntacticDegree = 0; // upper bound from the tree's shape
  int degree = 0;          // exact total degree (or the bound if expansion was too large)
  bool degreeExact = true; // false when the expansion budget was exceeded
};

// Throws FormulaError for unbound parameters (listing all of them), non-polynomial constructs,
// non-finite values, a constant or identically zero formula, and degrees above kMaxDegree.
// expansionBudget: what the exact degree may cost (expand.h: the viewer's, or the batch one).
BoundFormula bindFormula(const Tree& tree, const ParameterMap& params, std::int64_t expansionBudget = kExpansionBudget);

// Parse + bind in one step.
BoundFormula compileFormula(std::string_view source, const ParameterMap& params,
                            std::int64_t expansionBudget = kExpansionBudget);

// Evaluates a folded tree directly, node by node (no tape). The test oracle uses this so that
// it shares no evaluation code with the frustum-form path.
double evaluateTree(const Tree& folded, double x, double y, double z);

// Prints a folded tree back as a formula that parses to the same polynomial.
std::string printFormula(const Tree& tree);

} // namespace sc::expr
