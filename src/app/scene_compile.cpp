#include "app/scene_compile.h"

#include <algorithm>
#include <string>

namespace sc::app {

namespace {

// "surface 1 (the second): " where the scene has several: numbered from 0, as the EXR's S
// channels and the Python package count them.
std::string surfaceLabel(const Scene& scene, int i) {
  static const char* const kOrdinals[] = {"first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth"};
  if (scene.surfaceCount() < 2) return "";
  return "surface " + std::to_string(i) + " (the " + (i < 8 ? kOrdinals[i] : "next") + "): ";
}

expr::BoundFormula compileSurface(const Scene& scene, int i, std::int64_t budget) {
  const SceneSurface s = scene.surface(i);
  try {
    return expr::compileFormula(s.formula, s.parameterValues(), budget);
  } catch (const expr::FormulaError& e) {
    const std::string origin = scene.formulaOrigin(i);
    throw UserError{kExitBadInput,
                    (origin.empty() ? "" : origin + ": ") + surfaceLabel(scene, i) + e.describe(s.formula)};
  }
}

} // namespace

CompiledScene compileScene(const Scene& scene, bool allCrossings, std::int64_t expansionBudget) {
  CompiledScene c;
  c.bound = compileSurface(scene, 0, expansionBudget);
  c.tape = expr::Tape(c.bound.folded);
  c.degree = c.bound.degree;
  if (!scene.layered() && !allCrossings) return c;
  c.degree = 1;
  for (int i = 0; i < scene.surfaceCount(); ++i) {
    CompiledSurface cs;
    cs.bound = i == 0 ? c.bound : compileSurface(scene, i, expansionBudget);
    if (!scene.surface(i).visible) continue;
    cs.tape = expr::Tape(cs.bound.folded);
    cs.index = i;
    c.degree = std::max(c.degree, cs.bound.degree);
    c.surfaces.push_back(std::move(cs));
  }
  return c;
}

RenderRequest sceneRequest(const Scene& scene, const CompiledScene& compiled, int width, int height) {
  RenderRequest req;
  req.formula = &compiled.tape;
  req.degree = compiled.degree;
  for (const CompiledSurface& cs : compiled.surfaces) {
    const SceneSurface s = scene.surface(cs.index);
    req.surfaces.push_back(RenderSurface{&cs.tape, cs.index, s.front, s.back, s.opacity});
  }
  if (!compiled.surfaces.empty()) req.formula = req.surfaces.front().formula;
  req.intersectionLines = scene.intersectionLines;
  if (compiled.surfaces.empty() && (scene.layered() || !scene.visible)) // every surface hidden: none drawn
    req.surfaces.push_back(RenderSurface{&compiled.tape, 0, scene.shading.front, scene.shading.back, 0.0});
  req.camera = scene.effectiveCamera();
  req.clip = scene.clip;
  req.shading = scene.shading;
  req.width = width;
  req.height = height;
  return req;
}

} // namespace sc::app
