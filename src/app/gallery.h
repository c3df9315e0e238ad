// The gallery of famous surfaces: the scene files in assets/surfaces/.
#pragma once

#include "core/scene.h"

#include <string>
#include <vector>

namespace sc::app {

// Surfcast's data folder, found from the executable's own path so that an installed tree
// works wherever it is moved (nothing in the binary names the source tree): share/surfcast
// beside the executable in a build tree (where CMake links it to the source tree), else
// ../share/surfcast from bin/ in an install (SURFCAST_SHAREDIR_FROM_BIN). It holds assets/
// (the gallery) and screenshots/gallery (the viewer's thumbnails).
std::string shareDirectory();

// The assets folder: $SURFCAST_ASSETS, else shareDirectory()/assets.
std::string assetDirectory();

// All gallery scene file paths, sorted by file name.
std::vector<std::string> galleryFiles();

// Loads a gallery surface by name (the scene's name, e.g. barth-sextic). Throws UserError
// with the closest names when there is no such surface.
Scene loadGallerySurface(const std::string& name);

// The default surface of `surfcast render` and `scripts/run`.
inline constexpr const char* kDefaultSurface = "barth-sextic";

} // namespace sc::app
