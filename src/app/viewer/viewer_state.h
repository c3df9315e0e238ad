// The viewer's state, shared by its loop (viewer.cpp), panel (viewer_panel.cpp) and event
// script (viewer_script.cpp). Internal to the viewer.
#pragma once

#include "app/scene_options.h"
#include "app/viewer/orbit_camera.h"
#include "core/singular_marks.h"
#include "core/scene.h"
#include "gl/objects.h"
#include "platform/glfw_context.h"
#include "render/gpu/gpu_renderer.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

struct ImDrawList;

namespace sc::app::viewer {

using Clock = std::chrono::steady_clock;

struct ScriptEvent {
  std::string command; // see viewer_script.cpp
  std::vector<std::string> args;
  int line = 0;
};

struct Animation {
  bool playing = false;
  int parameter = 0;   // index into the scene's parameters
  double speed = 0.25; // of the range per second
  bool bounce = true;  // else loop
  double direction = 1.0;
};

struct SingularJob; // viewer_singular.cpp

struct State {
  std::unique_ptr<platform::GlfwWindow> window;
  std::unique_ptr<GpuRenderer> gpu;
  int maxDegree = 40; // the highest degree gpu draws (GpuRenderer::maxDegree)

  Scene scene; // the last good scene, on screen
  std::optional<CompiledScene> compiled;
  int selected = 0;                            // the surface the formula editor, parameters and colours edit
  std::string formulaText;                     // what the user types
  std::vector<ParameterRange> knownParameters; // every parameter seen, with its last value
  std::string formulaError;                    // shown under the editor; the last good surface stays
  std::string message;                         // last event worth telling (errors, saves, screenshots)
  std::vector<std::string> gallery;
  int galleryIndex = -1;
  std::vector<gl::Texture> thumbnails; // per gallery entry; empty handle: none (yet)
  std::size_t thumbnailsTried = 0;     // entries looked up so far (a few per frame)
  std::string scenePath = "scene.toml";

  OrbitCamera orbit;
  Animation animation;
  int aa = 2; // anti-aliasing at rest
  double targetFps = 30.0;
  double scale = 1.0; // internal resolution while interacting
  bool overlay = true;
  bool showHelp = false;
  bool showGallery = false; // open the gallery section (scripts)
  bool quit = false;

  // Rendering bookkeeping.
  bool dirty = true;    // the scene or view changed since the last render
  bool refined = false; // the last render was full resolution with anti-aliasing
  Clock::time_point lastChange = Clock::now();
  double lastFrameMs = 0.0;
  double lastCpuShare = 0.0; // the share of the last frame's rays redone on the CPU
  int internalWidth = 0, internalHeight = 0;
  long long framesDrawn = 0, rendersDone = 0;
  std::set<int> compiledDegrees;
  int pendingCompileDegree = -1; // a degree whose programs are built on the next frame

  std::string pendingWindowShot; // the whole window (panel included) is saved here after drawing

  // The singular points (viewer_singular.cpp).
  bool showSingular = false;
  std::shared_ptr<SingularJob> singularJob;
  std::vector<std::shared_ptr<SingularJob>> retiredSingularJobs; // stopped, not yet finished
  std::vector<SingularMark> singularMarks; // placed for the render singularMarksFor
  long long singularMarksFor = -1;
  std::string singularStatus; // the panel's line: computing, or the counts

  // The script.
  std::vector<ScriptEvent> script;
  std::size_t scriptNext = 0;
  Clock::time_point scriptWaitUntil = Clock::now();
  bool scripted = false;

  void changed() {
    dirty = true;
    refined = false;
    lastChange = Clock::now();
  }
};

// viewer_actions.cpp (no window, no GL). Every edit below either takes effect or leaves the
// scene on screen as it was, with the reason in the panel (and on stdout, for scripts and logs).
void notify(State& s, const std::string& message);    // the panel's message line
bool applyFormula(State& s, const std::string& text); // false: error kept in formulaError
void setParameter(State& s, const std::string& name, double value);
void setParameterRange(State& s, const std::string& name, double min, double max);
bool loadSceneIntoViewer(State& s, const Scene& scene, const std::string& origin);
void loadSceneFileIntoViewer(State& s, const std::string& path); // .toml or .jsurf
void saveSceneFile(State& s, const std::string& path);
Scene currentScene(const State& s);   // camera and clip ball from the orbit
// The first surface point under (u, v) of the view (0..1 from its top-left corner), traced on the
// CPU from the formula (core/pick.h); none where the ray meets no surface.
std::optional<glm::dvec3> surfaceUnder(const State& s, double u, double v);
// Wheel steps toward the surface under (u, v), which stays there (about the ball's centre where
// there is none); a double click's re-centring of the view and the ball on it.
void zoomToward(State& s, double u, double v, double steps);
void recentreOn(State& s, double u, double v);
void stepGallery(State& s, int step); // Page Up / Page Down
// The scene's surfaces (1..kMaxSurfaces): the formula editor, the parameters and the colours
// edit the selected one.
void selectSurface(State& s, int surface);
void addSurface(State& s);                 // a translucent unit sphere, selected
void removeSurface(State& s, int surface); // the last one stays
void setSurfaceVisible(State& s, int surface, bool visible);
void setSurfaceOpacity(State& s, int surface, double opacity);
void setSurfaceColors(State& s, int surface, const glm::dvec3& front, const glm::dvec3& back);
// The request that draws the scene on screen from the orbit camera.
RenderRequest viewRequest(const State& s, int width, int height, int aa);
// The animated parameter moved on by dt seconds (bounce or loop); a value the formula refuses
// pauses the animation, once, with the reason.
void animateParameter(State& s, double dt);

// viewer.cpp: the window, the frame loop, input, rendering, screenshots.
void takeScreenshot(State& s, const std::string& path);
void viewRect(const State& s, int& x, int& y, int& width, int& height);

// viewer_panel.cpp
inline constexpr int kPanelWidth = 340;
void drawPanel(State& s);
void drawOverlay(const State& s);

// viewer_singular.cpp: each frame, the search started, restarted or collected and the marks
// placed; then drawn onto the view's draw list at its top-left corner (x0, y0).
void updateSingular(State& s);
void drawSingularOverlay(const State& s, ImDrawList* list, float x0, float y0);

// viewer_script.cpp
std::vector<ScriptEvent> loadScript(const std::string& path); // throws UserError
void runScript(State& s);                                     // one step per frame when due

} // namespace sc::app::viewer
