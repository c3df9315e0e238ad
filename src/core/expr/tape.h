// A compiled formula: a flat instruction tape evaluated in double, as written.
//
// The folded tree is lowered to straight-line code: identical subexpressions are shared
// (hash-consing; the same operations on the same inputs give the same doubles, so this keeps
// "as written"), integer powers become square-and-multiply chains, and slots are reused once a
// value is dead, so the working set stays small. evaluateBatch() runs each instruction over a
// block of points at a time (structure of arrays), which the compiler vectorizes; this is the
// hot loop of the CPU stage, F at (d+1)^3 nodes every frame.
#pragma once

#include "core/double_double.h"
#include "core/triple_double.h"
#include "core/expr/ast.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sc::expr {

enum class Op : std::uint8_t { Const, X, Y, Z, Neg, Add, Sub, Mul, Div };

struct Instruction {
  Op op;
  std::uint32_t out; // slot written
  std::uint32_t a;   // operand slots
  std::uint32_t b;
  double value; // Const only
};

class Tape {
public:
  static constexpr std::size_t kBlock = 64; // points per batch step

  Tape() = default;
  explicit Tape(const Tree& folded); // folded tree from bindFormula

  double evaluate(double x, double y, double z) const;
  // out[i] = f(x[i], y[i], z[i]) for i < n.
  void evaluateBatch(const double* x, const double* y, const double* z, double* out, std::size_t n) const;
  // The same in double-double (core/double_double.h), for the high-degree CPU stage.
  void evaluateBatch(const DoubleDouble* x, const DoubleDouble* y, const DoubleDouble* z, DoubleDouble* out,
                     std::size_t n) const;
  // And in triple-double (core/triple_double.h), for the CPU stage from kTripleDoubleDegree.
  void evaluateBatch(const TripleDouble* x, const TripleDouble* y, const TripleDouble* z, TripleDouble* out,
                     std::size_t n) const;

  // f and ∇f at one point in double-double (forward-mode derivatives through the tape): the
  // normal at a hit found on a ray polynomial (core/ray_polynomial.h).
  void evaluateWithGradient(const DoubleDouble point[3], DoubleDouble& value, DoubleDouble gradient[3]) const;
  // ∇f at a point in double-double with a rigorous bound on its rounding: the exact gradient of
  // the formula as written (its constants the doubles it holds) lies within error[a] of
  // gradient[a]. A running error bound through the tape (tape.cpp: Bounded), for the singular
  // points' proofs, where the expanded polynomial's own rounding is too wide.
  void gradientWithBound(const double point[3], DoubleDouble gradient[3], double error[3]) const;

  std::size_t size() const { return m_code.size(); }
  std::size_t slotCount() const { return m_slots; }
  const std::vector<Instruction>& code() const { return m_code; }
  std::uint32_t resultSlot() const { return m_result; }

private:
  template <class Real> void run(const Real* x, const Real* y, const Real* z, Real* out, std::size_t n) const;

  std::vector<Instruction> m_code;
  std::size_t m_slots = 0;
  std::uint32_t m_result = 0;
};

} // namespace sc::expr
