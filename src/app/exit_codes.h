// Process exit codes of the surfcast command (README.md, docs/errors.md).
#pragma once

#include <string>

namespace sc::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitDifferent = 1,  // reserved for image comparisons: images differ
  kExitBadInput = 2,   // bad usage, formula, scene, parameter, size
  kExitIo = 3,         // a file could not be read or written
  kExitNoRenderer = 4, // no renderer can run (no GL context, a GL failure)
  kExitInternal = 5,   // an internal error (a bug)
  kExitStopped = 6,    // stopped by --timeout: what was printed is incomplete
};

// An error for the user: one line (what, where, what to do) and an exit code.
struct UserError {
  int code;
  std::string message;
};

} // namespace sc::app
