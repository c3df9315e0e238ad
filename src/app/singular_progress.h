// Progress of a singular points' search on stderr, once a second after the first (on a
// terminal one line, rewritten), and its --timeout.
#pragma once

#include "core/singular_points.h"

#include <functional>

namespace sc::app {

// For SingularOptions::progress: stops the search once `timeout` seconds have passed (0: never).
std::function<bool(const SingularProgress&)> singularProgressOnStderr(double timeout);
// Ends a progress line on a terminal (after the search).
void endSingularProgress();

} // namespace sc::app
