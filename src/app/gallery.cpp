#include "app/gallery.h"

#include "app/exit_codes.h"
#include "io/executable.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <ios>

namespace sc::app {
namespace fs = std::filesystem;

std::string shareDirectory() {
  std::error_code ec;
  const fs::path bin = io::executableDirectory();
  const fs::path buildTree = bin / "share" / "surfcast"; // a link to the source tree (CMakeLists.txt)
  if (fs::is_directory(buildTree / "assets", ec)) return buildTree.string();
  return (bin / SURFCAST_SHAREDIR_FROM_BIN).lexically_normal().string();
}

std::string assetDirectory() {
  if (const char* env = std::getenv("SURFCAST_ASSETS"); env && *env) return env;
  return shareDirectory() + "/assets";
}

std::vector<std::string> galleryFiles() {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(assetDirectory()) / "surfaces", ec))
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Gallery file names are NN-name.toml; the name is the part after the number.
std::string nameOf(const std::string& path) {
  std::string stem = fs::path(path).stem().string();
  const std::size_t dash = stem.find('-');
  if (dash != std::string::npos && dash > 0 &&
      std::all_of(stem.begin(), stem.begin() + static_cast<long>(dash), ::isdigit))
    stem = stem.substr(dash + 1);
  return stem;
}

} // namespace

Scene loadGallerySurface(const std::string& name) {
  const std::vector<std::string> files = galleryFiles();
  if (files.empty())
    throw UserError{kExitIo,
                    "no gallery found in " + assetDirectory() + "/surfaces: set SURFCAST_ASSETS to the assets folder"};
  std::vector<std::pair<std::size_t, std::string>> near;
  for (const std::string& f : files) {
    const std::string n = nameOf(f);
    if (n == name) {
      Scene s = loadScene(f);
      if (s.name.empty()) s.name = n;
      return s;
    }
    near.emplace_back(editDistance(name, n), n);
  }
  std::sort(near.begin(), near.end());
  std::string hint;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, near.size()); ++i) hint += (i ? ", " : "") + near[i].second;
  throw UserError{kExitBadInput,
                  "no gallery surface named '" + name + "'; closest: " + hint + " (surfcast list shows all)"};
}

} // namespace sc::app
