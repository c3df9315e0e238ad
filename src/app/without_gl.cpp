// The GPU entry points of app/gpu_session.h in a build without GL (SURFCAST_WITH_GL=OFF): each
// refuses in one line with exit code 4, saying what to do instead.
#include "app/gpu_session.h"

#include "app/exit_codes.h"

namespace sc::app {
namespace {

const char* const kNoGl = "this surfcast was built without GL (SURFCAST_WITH_GL=OFF)";

} // namespace

bool gpuBuiltIn() { return false; }

bool hardwareGpuPresent() { return false; }

std::string describeRenderer() { return std::string("cpu only: ") + kNoGl; }

std::unique_ptr<GpuSession> openGpuSession(const RendererChoice&) {
  throw UserError{kExitNoRenderer, std::string(kNoGl) + ": use --renderer cpu, or rebuild with SURFCAST_WITH_GL=ON"};
}

int runGpuBench(const GpuBenchOptions&) {
  throw UserError{kExitNoRenderer,
                  std::string(kNoGl) + ": use surfcast bench --stage cpu, or rebuild with SURFCAST_WITH_GL=ON"};
}

} // namespace sc::app
