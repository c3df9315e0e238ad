#include "app/viewer/viewer.h"

#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/viewer/viewer_state.h"
#include "gl/gl_api.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

namespace sc::app {
namespace viewer {

void viewRect(const State& s, int& x, int& y, int& width, int& height) {
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(s.window->window(), &fbw, &fbh);
  x = std::min(kPanelWidth, fbw);
  y = 0;
  width = std::max(0, fbw - x);
  height = std::max(0, fbh);
}

namespace {

bool interacting(const State& s) {
  const double sinceChange = std::chrono::duration<double>(Clock::now() - s.lastChange).count();
  return s.animation.playing || ImGui::IsMouseDragging(0) || ImGui::IsMouseDragging(1) || ImGui::IsMouseDragging(2) ||
         sinceChange < 0.25;
}

// Renders when needed: reduced resolution while interacting, full resolution with AA at rest.
void renderIfNeeded(State& s) {
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  if (w < 1 || h < 1 || !s.compiled) return; // minimized or the panel fills the window
  const bool moving = interacting(s);
  if (!s.dirty && (s.refined || moving)) return;
  if (s.pendingCompileDegree >= 0) {
    // Shown for one frame ("compiling..." in the overlay) before the build blocks.
    if (s.framesDrawn % 2 == 0) return;
    s.compiledDegrees.insert(s.pendingCompileDegree);
    s.pendingCompileDegree = -1;
  }
  const bool full = !moving;
  const double scale = full ? 1.0 : s.scale;
  const int iw = std::max(1, static_cast<int>(w * scale)), ih = std::max(1, static_cast<int>(h * scale));
  const auto t0 = Clock::now();
  try {
    RenderRequest req = viewRequest(s, iw, ih, full ? s.aa : 1);
    req.frameOfSequence = true; // the viewer's frames: auto's precision may adapt (a screenshot does not)
    s.lastCpuShare = s.gpu->render(req).stats.repairedFraction();
  } catch (const std::exception& e) {
    notify(s, std::string("render failed: ") + e.what() + " (showing the last image)");
    s.dirty = false;
    return;
  }
  s.lastFrameMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  s.internalWidth = iw;
  s.internalHeight = ih;
  s.rendersDone++;
  s.dirty = false;
  s.refined = full;
  if (!full) {
    // Hold the target frame rate: shrink the internal resolution when slow, grow it when fast.
    const double budget = 1000.0 / s.targetFps;
    if (s.lastFrameMs > 1.1 * budget) s.scale = std::max(0.15, s.scale * std::sqrt(budget / s.lastFrameMs));
    else if (s.lastFrameMs < 0.6 * budget) s.scale = std::min(1.0, s.scale * 1.15);
  }
}

void handleMouseAndKeys(State& s) {
  ImGuiIO& io = ImGui::GetIO();
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseDragging(0) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      s.orbit.rotate(io.MouseDelta.x, io.MouseDelta.y, h);
      s.changed();
    }
    if ((ImGui::IsMouseDragging(1) || ImGui::IsMouseDragging(2)) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      s.orbit.pan(io.MouseDelta.x, io.MouseDelta.y, h);
      s.changed();
    }
    // The wheel (and a touchpad's pinch, which GLFW reports as it) zooms toward the surface
    // under the cursor; a double click centres the view and the ball on it.
    const double u = (static_cast<double>(io.MousePos.x) - x) / std::max(1, w);
    const double v = (static_cast<double>(io.MousePos.y) - y) / std::max(1, h);
    if (io.MouseWheel != 0) zoomToward(s, u, v, io.MouseWheel);
    if (ImGui::IsMouseDoubleClicked(0)) recentreOn(s, u, v);
  }
  if (io.WantCaptureKeyboard) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_R)) {
    s.orbit.reset(s.scene.effectiveCamera(), s.scene.clip.radius, s.scene.clip.center);
    s.changed();
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_S)) {
    int n = 1;
    while (std::filesystem::exists("surfcast-view-" + std::to_string(n) + ".png")) ++n;
    takeScreenshot(s, "surfcast-view-" + std::to_string(n) + ".png");
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_F)) s.overlay = !s.overlay;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE))
    s.animation.playing = !s.animation.playing && !s.scene.parametersOf(s.selected).empty();
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) s.quit = true;
  const int step = ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN) ? 1 : ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP) ? -1 : 0;
  if (step != 0) stepGallery(s, step);
}

// The rendered image fills the view rectangle, under the panel and the overlay.
void drawView(const State& s) {
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  if (w < 1 || h < 1 || s.rendersDone == 0) return;
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(x), static_cast<float>(y)));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(w), static_cast<float>(h)));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
  ImGui::Begin("view", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoSavedSettings);
  // GL rows run bottom-up: flip v.
  const ImTextureID texture = reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(s.gpu->colorTexture()));
  ImGui::Image(texture, ImVec2(static_cast<float>(w), static_cast<float>(h)), ImVec2(0, 1), ImVec2(1, 0));
  drawSingularOverlay(s, ImGui::GetWindowDrawList(), static_cast<float>(x), static_cast<float>(y));
  ImGui::End();
  ImGui::PopStyleVar(2);
}

// The whole window, panel included, as drawn (the back buffer before the swap).
void saveWindow(State& s, int width, int height) {
  Image img(width, height);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(width) * height * 4);
  gl::gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl::gl.ReadBuffer(GL_BACK);
  gl::gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 4; ++c)
        img.at(x, height - 1 - y)[c] =
            c == 3 ? 1.0f : bytes[(static_cast<std::size_t>(y) * width + x) * 4 + c] / 255.0f;
  try {
    io::writeImage(s.pendingWindowShot, img, {});
    notify(s, "saved window " + s.pendingWindowShot);
  } catch (const io::IoError& e) {
    notify(s, e.what());
  }
  s.pendingWindowShot.clear();
}

} // namespace

// The screenshot: the current view at full resolution through the same renderer as
// `surfcast render`, with the reproducible metadata.
void takeScreenshot(State& s, const std::string& path) {
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  if (w < 1 || h < 1 || !s.compiled) {
    notify(s, "no view to save: the window is too small; enlarge it");
    return;
  }
  try {
    RenderRequest req = viewRequest(s, w, h, s.aa);
    req.readBack = true;
    const RenderResult r = s.gpu->render(req);
    const Scene shown = currentScene(s);
    io::writeImage(path, r.color,
                   {{"surfcast:scene", sceneToToml(shown)},
                    {"surfcast:size", std::to_string(w) + "x" + std::to_string(h)},
                    {"surfcast:formula", shown.formula},
                    {"surfcast:degree", std::to_string(s.compiled->degree)},
                    {"surfcast:aa", std::to_string(s.aa)},
                    {"surfcast:renderer", "gpu"}});
    s.refined = false; // the target was redrawn at full resolution: show the refined view again
    s.dirty = true;
    notify(s, "saved " + path);
  } catch (const UserError& e) {
    notify(s, e.message);
  } catch (const io::IoError& e) {
    notify(s, e.what());
  } catch (const std::exception& e) {
    notify(s, std::string("screenshot failed: ") + e.what());
  }
}

// Dear ImGui's context and its GLFW and OpenGL 3 backends for the life of the loop: made on
// the window's context, torn down in reverse order however the loop ends (an exception too).
class ImGuiSession {
public:
  explicit ImGuiSession(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini files left in the user's folders
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~ImGuiSession() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
};

} // namespace viewer

int runViewer(const ViewerOptions& options) {
  using namespace viewer;
  State s;
  try {
    s.window = std::make_unique<platform::GlfwWindow>(options.width, options.height, "Surfcast");
    s.gpu = std::make_unique<GpuRenderer>();
    s.maxDegree = s.gpu->maxDegree();
  } catch (const platform::ContextError& e) {
    throw UserError{kExitNoRenderer, std::string(e.what())};
  } catch (const gl::GlError& e) {
    throw UserError{kExitNoRenderer, std::string("GPU renderer: ") + e.what()};
  }
  for (const std::string& f : galleryFiles()) s.gallery.push_back(loadScene(f).name);
  if (!options.script.empty()) {
    s.script = loadScript(options.script);
    s.scripted = true;
  }
  if (!loadSceneIntoViewer(s, options.scene, options.scene.name)) throw UserError{kExitBadInput, s.message};

  const ImGuiSession imgui(s.window->window());
  auto last = Clock::now();
  while (!glfwWindowShouldClose(s.window->window()) && !s.quit) {
    glfwPollEvents();
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (s.scripted) runScript(s);
    handleMouseAndKeys(s);
    animateParameter(s, dt);
    renderIfNeeded(s);
    updateSingular(s);
    drawView(s);
    drawPanel(s);
    drawOverlay(s);

    ImGui::Render();
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(s.window->window(), &fbw, &fbh);
    gl::gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::gl.Viewport(0, 0, fbw, fbh);
    const glm::dvec4 bg = s.scene.shading.background;
    gl::gl.ClearColor(static_cast<float>(bg.r), static_cast<float>(bg.g), static_cast<float>(bg.b), 1.0f);
    gl::gl.Clear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!s.pendingWindowShot.empty()) saveWindow(s, fbw, fbh);
    s.window->swapBuffers();
    ++s.framesDrawn;
    if (!s.scripted && !s.dirty && s.refined && !s.animation.playing) glfwWaitEventsTimeout(0.1); // idle: no busy loop
  }
  if (s.scripted)
    std::printf(
        "viewer: %lld frames drawn, %lld renders, UI %.1f FPS, formula %s, degree %d, last render %.1f ms at %dx%d, "
        "%.2f%% of its rays redone on the CPU, clip radius %.3g\n",
        s.framesDrawn, s.rendersDone, ImGui::GetIO().Framerate, s.scene.formula.c_str(),
        s.compiled ? s.compiled->degree : 0, s.lastFrameMs, s.internalWidth, s.internalHeight, 100.0 * s.lastCpuShare,
        s.orbit.clipRadius());
  return kExitOk;
}

} // namespace sc::app
