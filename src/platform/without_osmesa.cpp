// The OSMesa fallback in a build without it (SURFCAST_WITH_OSMESA=OFF): never a context, and
// the reason joins createHeadlessContext's one-line error.
#include "platform/context.h"

namespace sc::platform::detail {

std::unique_ptr<GlContext> createOsMesaContext(std::string& why) {
  why = "this surfcast was built without OSMesa (SURFCAST_WITH_OSMESA=OFF)";
  return nullptr;
}

} // namespace sc::platform::detail
