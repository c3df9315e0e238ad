// The gallery of famous surfaces: the scene files in assets/surfaces/.
#pragma once

#include "core/scene.h"

#include <string>
#include <vector>

namespace sc::app {

// The assets folder: $SURFCAST_ASSETS, else the source tree's assets/ (compiled in), else
// ../share/surfcast/assets beside the executable.
std::string assetDirectory();

// All gallery scene file paths, sorted by file name.
std::vector<std::string> galleryFiles();

// Loads a gallery surface by name (the scene's name, e.g. barth-sextic). Throws UserError
// with the closest names when there is no such surface.
Scene loadGallerySurface(const std::string& name);

// The default surface of `surfcast render` and `scripts/run`.
inline constexpr const char* kDefaultSurface = "barth-sextic";

} // namespace sc::app
