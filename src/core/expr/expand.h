// Exact total degree by expansion into monomials.
//
// Only the degree is wanted, but cancellation (x+x-2*x, (x^2+1)^2-x^4) can only be seen in the
// expanded coefficients. Each coefficient c carries a magnitude m computed by the same
// operations on |.| (no cancellation possible); the rounding error of c is at most a small
// multiple of eps * m, so a coefficient with |c| <= kCancelTolerance * m is a cancellation
// and counts as zero. The expansion is used for the degree (and tests) only: evaluation
// always runs the formula as written (tape.h).
#pragma once

#include "core/expr/ast.h"

#include <cstdint>
#include <unordered_map>

namespace sc::expr {

inline constexpr double kCancelTolerance = 1e-11;
// Upper bound on coefficient-pair products an expansion may do before it gives up. Every
// gallery formula needs under 2,000; a dense degree-40 polynomial in three variables, (x+y+z+1)^40,
// about 3 million. Each product is a hash-map update (~35 ns, ~10x that under AddressSanitizer),
// so the budget keeps a hopeless expansion under 0.2 s while the user types.
inline constexpr std::int64_t kExpansionBudget = 4'000'000;

struct Monomial {
  double coefficient = 0.0;
  double magnitude = 0.0;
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
ExpansionResult expandDegree(const Tree& folded);

} // namespace sc::expr
