// The most memory a render may plan to use (render/memory_estimate.h), and the check.
#pragma once

#include "render/render_types.h"

#include <cstddef>
#include <string>

namespace sc::app {

struct MemoryLimit {
  std::size_t bytes = 0;
  std::string why; // "3/4 of this machine's 23.4 GiB", "the process limit (ulimit -v)", "--memory-limit"
};

// gib > 0: that many GiB (--memory-limit). Else the smallest of 3/4 of physical memory, the
// cgroup's memory.max (a container) and the address-space limit (ulimit -v): past any of them
// the render ends in bad_alloc or is killed.
MemoryLimit memoryLimit(double gib);

// Throws UserError (2) where the render's estimate is over the limit: the estimate, the limit
// and what to do.
void checkMemory(const RenderRequest& req, bool gpu, int channels, double limitGib);

} // namespace sc::app
