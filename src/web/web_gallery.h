// The gallery in the page's module: the scene files of assets/surfaces, embedded at /gallery
// (src/web/CMakeLists.txt), as the command's gallery reads them from its data folder.
#pragma once

#include "core/scene.h"

#include <string>

namespace sc::web {

// [{"name", "title"}...], in file order.
std::string galleryJson();
// The gallery scene called `name`; throws std::runtime_error naming the gallery where there is none.
Scene loadGalleryScene(const std::string& name);

} // namespace sc::web
