// The gallery scene files for tests (assets/surfaces, path compiled in as SURFCAST_ASSETS).
#pragma once

#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "core/scene.h"
#include "render/render_types.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace sc::test {

inline std::vector<Scene> loadGallery() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SURFCAST_ASSETS) + "/surfaces"))
    if (e.path().extension() == ".toml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<Scene> scenes;
  for (const std::string& f : files) scenes.push_back(loadScene(f));
  return scenes;
}

// A square render of a gallery scene with surface buffers, for the agreement tests.
inline RenderRequest galleryRequest(const Scene& scene, const expr::Tape& tape, int degree, int size) {
  RenderRequest req;
  req.formula = &tape;
  req.degree = degree;
  req.camera = scene.effectiveCamera();
  req.clip = scene.clip;
  req.width = req.height = size;
  req.surfaceBuffers = true;
  return req;
}

// The surfaces of a layered gallery scene (Scene::layered: several, or translucent), compiled
// and added to a request for the compositing renderers, as app::sceneRequest does.
struct LayeredSurfaces {
  std::vector<std::unique_ptr<expr::Tape>> tapes;
  void addTo(const Scene& scene, RenderRequest& req) {
    if (!scene.layered()) return;
    req.degree = 1;
    for (int i = 0; i < scene.surfaceCount(); ++i) {
      const SceneSurface s = scene.surface(i);
      if (!s.visible) continue;
      const expr::BoundFormula bound = expr::compileFormula(s.formula, s.parameterValues());
      tapes.push_back(std::make_unique<expr::Tape>(bound.folded));
      req.surfaces.push_back(RenderSurface{tapes.back().get(), i, s.front, s.back, s.opacity});
      req.degree = std::max(req.degree, bound.degree);
    }
    req.formula = req.surfaces.front().formula;
    req.intersectionLines = scene.intersectionLines;
  }
};

} // namespace sc::test
