#include "app/memory_limit.h"

#include "app/exit_codes.h"
#include "render/memory_estimate.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

namespace sc::app {
namespace {

std::string gib(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

void lower(MemoryLimit& limit, double bytes, const std::string& why) {
  if (bytes > 0 && (limit.bytes == 0 || bytes < static_cast<double>(limit.bytes)))
    limit = {static_cast<std::size_t>(bytes), why};
}

} // namespace

MemoryLimit memoryLimit(double gibibytes) {
  if (gibibytes > 0) return {static_cast<std::size_t>(gibibytes * 1024 * 1024 * 1024), "--memory-limit"};
  MemoryLimit limit;
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  lower(limit, 0.75 * physical, "3/4 of this machine's " + gib(physical));
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  double max = 0;
  if (cgroup >> max) lower(limit, 0.9 * max, "9/10 of the container's memory.max");
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    lower(limit, 0.9 * static_cast<double>(as.rlim_cur), "9/10 of the process's address-space limit (ulimit -v)");
  return limit;
}

void checkMemory(const RenderRequest& req, bool gpu, int channels, double limitGib) {
  const MemoryLimit limit = memoryLimit(limitGib);
  const double need = static_cast<double>(estimatedRenderBytes(req, gpu, channels));
  if (limit.bytes == 0 || need <= static_cast<double>(limit.bytes)) return;
  throw UserError{kExitBadInput, "this render needs about " + gib(need) + " (" + std::to_string(req.width) + "x" +
                                     std::to_string(req.height) + ", --aa " + std::to_string(req.supersampling) +
                                     (req.compositing() ? ", --layers " + std::to_string(req.layers) : "") +
                                     (req.surfaceBuffers ? ", " + std::to_string(channels) + " channels" : "") +
                                     "), over the limit of " + gib(static_cast<double>(limit.bytes)) + " (" +
                                     limit.why +
                                     "): choose a smaller --size, --aa, --layers or fewer --aov, or raise the limit "
                                     "with --memory-limit GIB"};
}

} // namespace sc::app
