// The gallery scene files for tests (assets/surfaces, path compiled in as SURFCAST_ASSETS).
#pragma once

#include "core/scene.h"
#include "render/render_types.h"

#include <algorithm>
#include <filesystem>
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

} // namespace sc::test
