// libFuzzer target: the formula language must never crash, hang or trip a sanitizer; every
// input either compiles to a polynomial of degree 1..40 or throws FormulaError with a column
// inside the input.
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sc::expr::BoundFormula b = sc::expr::compileFormula(text, {{"a", 0.5}, {"b", -1.25}, {"e", 2.0}});
    if (b.degree < 1 || b.degree > sc::expr::kMaxDegree) std::abort();
    const sc::expr::Tape tape(b.folded);
    (void)tape.evaluate(0.25, -0.5, 0.75);
  } catch (const sc::expr::FormulaError& e) {
    if (e.column() < 1 || e.column() > static_cast<int>(size) + 1) std::abort();
  }
  return 0;
}
