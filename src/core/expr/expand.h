// Exact total degree by expansion into monomials.
//
// Only the degree is wanted, but cancellation (x+x-2*x, (x^2+1)^2-x^4) can only be seen in the
// expanded coefficients. Each coefficient c carries a magnitude m computed by the same
// operations on |.| (no cancellation possible); the rounding error of c is at most a small
// multiple of eps * m, so a coefficient with |c| <= kCancelTolerance * m is a cancellation
// and counts as zero. But first, exactness: a coefficient every operation of which was exact
// (error-free transformations: the product's and the sum's rounding error is 0, as for the
// integers of most formulas) is zero exactly when it is 0, and a true zero is dropped at once,
// so that it adds no magnitude to the products it would enter. Why: in
// ((x+y+z+1)^40-(x+y+z)^40)*((x+y)^40-(y+x)^40+1) the cancelled terms of the second factor kept
// magnitudes ~1e11, which made the product's x^39 (coefficient 40) look like rounding: degree
// 38 was taken for 39, and the picture was empty. The expansion is used for the degree (and
// tests) only: evaluation always runs the formula as written (tape.h).
#pragma once

#include "core/expr/ast.h"

#include <cstdint>
#include <unordered_map>

namespace sc::expr {

inline constexpr double kCancelTolerance = 1e-11;
// Upper bound on coefficient-pair products an expansion may do before it gives up. Every
// gallery formula needs under 2,000; a dense degree-40 polynomial in three variables, (x+y+z+1)^40,
// about 3 million. Each product is a hash-map update (tens of ns, ten times that under
// AddressSanitizer), so the budget keeps a hopeless expansion short while the user types.
inline constexpr std::int64_t kExpansionBudget = 4'000'000;
// The budget where no one is typing (a render, the Python package): 16x. Why: a
// formula whose bound is 80 and whose degree is 40, such as ((x+y+z+1)^40-(x+y+z)^40)*
// ((x+y)^40-(y+x)^40+1), needs ~5 million products; with the viewer's budget its bound was
// its degree and it was refused.
inline constexpr std::int64_t kBatchExpansionBudget = 64'000'000;

struct Monomial {
  double coefficient = 0.0;
  double magnitude = 0.0;
  bool exact = true; // every operation that made coefficient was exact
};

// Monomial x^i y^j z^k keyed as i | j << 10 | k << 20.
using Expansion = std::unordered_map<std::uint32_t, Monomial>;

inline std::uint32_t monomialKey(int i, int j, int k) {
  return static_cast<std::uint32_t>(i) | static_cast<std::uint32_t>(j) << 10 | static_cast<std::uint32_t>(k) << 20;
}
inline int monomialDegree(std::uint32_t key) {
  return static_cast<int>((key & 1023u) + (key >> 10 & 1023u) + (key >> 20 & 1023u));
}

struct ExpansionResult {
  bool complete = false; // false: over budget or a degree beyond 1023 per variable
  bool identicallyZero = false;
  int degree = 0;
  Expansion terms; // the non-cancelled monomials
};

// Expands a folded tree (Number Variable Negate Add Sub Mul Div Pow only).
ExpansionResult expandDegree(const Tree& folded, std::int64_t budget = kExpansionBudget);

} // namespace sc::expr
