// libFuzzer target: a surf script (core/surf_script.h) runs into its images or stops with a
// SurfScriptError; a plane curve it draws (core/plane_curve.h) rasterizes or is refused.
#include "core/expr/error.h"
#include "core/expr/polynomial.h"
#include "core/plane_curve.h"
#include "core/surf_script.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const sc::SurfImage& image : sc::runSurfScript(text, "fuzz.pic", "fuzz.png")) {
      if (image.curveFormula.empty()) continue;
      try {
        const sc::expr::BoundFormula f = sc::expr::compileFormula(image.curveFormula, {});
        (void)sc::rasterizePlaneCurve(f.folded, sc::PlaneView{}, 16, 16, image.curveWidth);
      } catch (const sc::expr::FormulaError&) {
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const sc::SurfScriptError&) {
  }
  return 0;
}
