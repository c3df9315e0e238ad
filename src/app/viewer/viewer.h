// The interactive viewer: a GLFW window, a Dear ImGui side panel and the GPU renderer.
//
// Frame loop: input -> panel -> (re)render if the scene or view changed -> blit -> panel on
// top. G is recomputed only when the camera or parameters change (every render does the CPU
// stage, and renders happen only then); M and N only on resize or degree change (the GPU
// renderer caches them). While the user drags or an animation plays, the image is rendered at
// a reduced internal resolution chosen to hold the target frame rate, then refined to full
// resolution and anti-aliasing once the view rests, as SURFER does.
// Bad input never ends the viewer: a formula that does not parse keeps the last good surface
// on screen and shows the error with its column in the panel.
#pragma once

#include "app/scene_options.h"
#include "app/viewer/orbit_camera.h"
#include "core/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace sc::app {

struct ViewerOptions {
  Scene scene;
  std::string script; // replay timed events from this file (tests, demos), then quit
  int width = 1280;
  int height = 800;
};

// Opens the window and runs until the user quits. Throws UserError (exit 4) without a display.
int runViewer(const ViewerOptions& options);

} // namespace sc::app
