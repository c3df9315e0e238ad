// The headless GL context of a GPU command (render, bench), on the GL side of the app
// (SURFCAST_WITH_GL=ON; defined in app/gpu_session.cpp).
#pragma once

#include "platform/context.h"

#include <memory>
#include <string>

namespace sc::app {

// gl: "auto", "egl" or "osmesa". glDebug: the driver's KHR_debug messages on stderr (a one-line
// warning where the context has none). Throws UserError (exit 4) when no context can be made.
std::unique_ptr<platform::GlContext> openHeadlessContext(const std::string& gl, bool glDebug);

} // namespace sc::app
