#include "app/singular_progress.h"

#include <chrono>
#include <cstdio>
#include <memory>

#include <unistd.h>

namespace sc::app {
namespace {

bool g_lineOpen = false; // a progress line on a terminal, not yet ended

} // namespace

std::function<bool(const SingularProgress&)> singularProgressOnStderr(double timeout) {
  struct Clock {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    double reported = 0.0;
    bool tty = isatty(2) != 0;
  };
  auto clock = std::make_shared<Clock>();
  return [clock, timeout](const SingularProgress& at) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock->start).count();
    if (t >= clock->reported + 1.0) {
      clock->reported = t;
      std::fprintf(stderr, "%ssingular points: %lld boxes, %zu points so far, %.0f s%s", clock->tty ? "\r" : "",
                   at.boxes, at.points, t, clock->tty ? "" : "\n");
      g_lineOpen = clock->tty;
    }
    return timeout <= 0.0 || t < timeout;
  };
}

void endSingularProgress() {
  if (g_lineOpen) std::fputs("\n", stderr);
  g_lineOpen = false;
}

} // namespace sc::app
