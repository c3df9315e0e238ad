// The tokens of a surf script (core/surf_script.h): numbers, "strings", names and punctuation
// (two-character operators as one), with their lines; // and /* */ comments skipped. And the
// affine maps the interpreter applies to polynomials given as formula text.
#pragma once

#include "core/surf_script.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace sc {

struct Token {
  enum Kind { Number, String, Name, Punct, End } kind = End;
  std::string text;
  double number = 0.0;
  int line = 1;
  int column = 1; // of its first character, 1-based
};

// Line `line` (1-based) of text, without its newline ("" past the end).
std::string lineOf(std::string_view text, int line);

// Throws SurfScriptError (origin: the script's name) for a character, number, string or
// comment that does not end well.
std::vector<Token> tokenize(std::string_view text, const std::string& origin);

// A number as formula text that reads back to the same double (17 digits), in parentheses where
// negative, so that it can stand as a term anywhere.
std::string termText(double v);

// The rotation by `angle` about axis a (0 x, 1 y, 2 z), right-handed.
glm::dmat3 surfRotation(int a, double angle);

// f(A x + b) as formula text: the names x, y, z of f replaced at once by A's rows.
std::string substitutedAffine(const std::string& f, const glm::dmat3& a, const glm::dvec3& b);

// surf's diff(f, x | y | z): ∂f/∂(variable 0, 1, 2) as formula text, a sum of monomials (f
// expanded as core/expr/expand.h does: in double, exact for the integer coefficients of most
// scripts, each other one within an ulp of its coefficient's magnitude). "0" where f does
// not depend on the variable. Throws std::invalid_argument where f is not a polynomial in
// x, y, z or its expansion is over the batch budget.
std::string derivativeText(const std::string& f, int variable);

// f expanded into monomials (as derivativeText) where that text is under a quarter of f's, else
// f. Why: a script's polynomial built from others (cubic_co.pic's degree-9 covariant, 274,000
// characters written out, 220 monomials) runs as written on every ray's normal; expanded, its
// picture takes a second instead of 40. The expansion drops only coefficients that cancel to
// within kCancelTolerance of their magnitude, below what the written form's own rounding
// decides. Texts under kCompactFrom characters are kept as written.
inline constexpr std::size_t kCompactFrom = 20000;
std::string compactText(const std::string& f);

} // namespace sc
