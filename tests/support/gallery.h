// The gallery scene files for tests (assets/surfaces, path compiled in as SURFCAST_ASSETS).
#pragma once

#include "core/scene.h"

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

} // namespace sc::test
