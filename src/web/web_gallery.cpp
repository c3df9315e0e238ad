#include "web/web_gallery.h"

#include "web/web_json.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace sc::web {
namespace {

constexpr const char* kGalleryDir = "/gallery";

std::vector<std::string> galleryFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kGalleryDir))
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

} // namespace

std::string galleryJson() {
  Json list = Json::array();
  for (const std::string& file : galleryFiles()) {
    const Scene s = loadScene(file);
    list.push(Json().put("name", s.name).put("title", s.title));
  }
  return list.str();
}

Scene loadGalleryScene(const std::string& name) {
  for (const std::string& file : galleryFiles()) {
    Scene s = loadScene(file);
    if (s.name == name) return s;
  }
  throw std::runtime_error("the gallery has no surface called '" + name + "'");
}

} // namespace sc::web
