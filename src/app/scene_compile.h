// A scene's formulas compiled, and the request that renders it: what the command, the
// benchmarks, the Python package and the web page (src/web) start from. Apart from
// app/scene_options.h so that the web build, which has no image files or CLI, takes the same
// steps.
#pragma once

#include "app/exit_codes.h"
#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/scene.h"
#include "render/render_types.h"

#include <cstdint>
#include <vector>

namespace sc::app {

// One visible surface of a compositing scene, compiled.
struct CompiledSurface {
  expr::BoundFormula bound;
  expr::Tape tape;
  int index = 0; // in scene order
};

struct CompiledScene {
  expr::BoundFormula bound; // the first surface
  expr::Tape tape;
  // The visible surfaces, where the scene is layered (Scene::layered) or all crossings are
  // asked for (--aov roots): the compositing renderers' (RenderRequest::surfaces). Empty: the
  // first surface alone, opaque, first root.
  std::vector<CompiledSurface> surfaces;
  int degree = 1; // the highest of the surfaces rendered
};

// Parses, binds and compiles the scene's formulas. Throws UserError with the formula error
// and a caret under its column (and the surface's number where the scene has several).
// allCrossings: compile for compositing even where the scene is one opaque surface.
// expansionBudget: what the exact degree may cost (expr::kBatchExpansionBudget where no one types).
CompiledScene compileScene(const Scene& scene, bool allCrossings = false,
                           std::int64_t expansionBudget = expr::kExpansionBudget);

// The request that renders scene as it is (its camera, clip and shading) at width x height,
// with compiled's formula: the command, the benchmarks and the Python package start from it.
RenderRequest sceneRequest(const Scene& scene, const CompiledScene& compiled, int width, int height);

} // namespace sc::app
