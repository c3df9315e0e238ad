// surfcast view in a build without the viewer (SURFCAST_WITH_VIEWER=OFF or no GL): one line,
// exit code 4, and what to do instead.
#include "app/exit_codes.h"
#include "app/viewer/viewer.h"

namespace sc::app {

int runViewer(const ViewerOptions&) {
  throw UserError{kExitNoRenderer, "this surfcast was built without the viewer (SURFCAST_WITH_VIEWER=OFF): "
                                   "use surfcast render, or rebuild with SURFCAST_WITH_VIEWER=ON"};
}

} // namespace sc::app
