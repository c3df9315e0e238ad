#include "app/viewer/viewer.h"

#include "io/atomic_file.h"
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "io/image_io.h"
#include "app/viewer/viewer_state.h"
#include "core/expr/parser.h"
#include "gl/gl_api.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

namespace sc::app {
namespace viewer {

void rememberParameter(State& s, const ParameterRange& p) {
  for (ParameterRange& known : s.knownParameters)
    if (known.name == p.name) {
      known = p;
      return;
    }
  s.knownParameters.push_back(p);
}

void notify(State& s, const std::string& message) {
  s.message = message;
  std::printf("viewer: %s\n", message.c_str());
  std::fflush(stdout);
}

namespace {

// Compiles candidate and, only when it compiles and this GL driver draws its degree, makes it
// the scene on screen. Otherwise the reason goes to error and nothing changes: the last good
// surface stays.
bool commitScene(State& s, const Scene& candidate, std::string& error) {
  try {
    CompiledScene compiled = compileScene(candidate);
    const int degree = compiled.bound.degree;
    if (degree > s.gpu->maxDegree()) {
      error = "degree " + std::to_string(degree) + " is above what this GL driver draws (" +
              std::to_string(s.gpu->maxDegree()) + "): `surfcast render` draws it with the CPU renderer";
      return false;
    }
    s.scene = candidate;
    for (const ParameterRange& p : candidate.parameters) rememberParameter(s, p);
    s.compiled = std::move(compiled);
    if (!s.compiledDegrees.count(degree)) s.pendingCompileDegree = degree;
    s.changed();
    return true;
  } catch (const expr::FormulaError& e) {
    error = e.describe(candidate.formula);
  } catch (const UserError& e) {
    error = e.message;
  }
  return false;
}

ParameterRange* findParameter(Scene& scene, const std::string& name) {
  for (ParameterRange& p : scene.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

std::string parameterList(const Scene& scene) {
  std::string names;
  for (const ParameterRange& p : scene.parameters) names += (names.empty() ? "" : ", ") + p.name;
  return names.empty() ? "none" : names;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

} // namespace

bool applyFormula(State& s, const std::string& text) {
  Scene candidate = s.scene;
  candidate.formula = text;
  std::string error;
  try {
    // One slider per identifier of the formula: known ones keep their value and range (also
    // across an edit that passed through a typo), new ones start at 1 in [0, 2].
    candidate.parameters.clear();
    for (const std::string& name : expr::parameterNames(expr::parse(text))) {
      ParameterRange range{name, 1.0, 0.0, 2.0};
      for (const ParameterRange& p : s.knownParameters)
        if (p.name == name) range = p;
      candidate.parameters.push_back(range);
    }
    if (commitScene(s, candidate, error)) {
      s.formulaError.clear();
      return true;
    }
  } catch (const expr::FormulaError& e) {
    error = e.describe(text);
  }
  s.formulaError = error;
  if (s.scripted) notify(s, "formula error: " + error);
  return false;
}

void setParameter(State& s, const std::string& name, double value) {
  Scene candidate = s.scene;
  ParameterRange* p = findParameter(candidate, name);
  if (!p) {
    notify(s, "no parameter '" + name + "' in this formula (it has: " + parameterList(s.scene) + ")");
    return;
  }
  if (!std::isfinite(value)) {
    notify(s, "parameter " + name + " = " + number(value) + " is not a finite number: kept " + number(p->value));
    return;
  }
  p->value = value;
  p->min = std::min(p->min, value); // a typed value outside the slider widens it
  p->max = std::max(p->max, value);
  std::string error;
  if (!commitScene(s, candidate, error))
    notify(s, "parameter " + name + " = " + number(value) + ": " + error + "; kept " + number(findParameter(s.scene, name)->value));
}

void setParameterRange(State& s, const std::string& name, double min, double max) {
  ParameterRange* p = findParameter(s.scene, name);
  if (!p) {
    notify(s, "no parameter '" + name + "' in this formula (it has: " + parameterList(s.scene) + ")");
    return;
  }
  if (!(std::isfinite(min) && std::isfinite(max) && min < max)) {
    notify(s, "range of " + name + " [" + number(min) + ", " + number(max) + "]: needs finite MIN < MAX; kept [" +
                  number(p->min) + ", " + number(p->max) + "]");
    return;
  }
  p->min = min;
  p->max = max;
  rememberParameter(s, *p);
  if (p->value < min || p->value > max) setParameter(s, name, std::clamp(p->value, min, max));
}

bool loadSceneIntoViewer(State& s, const Scene& scene, const std::string& origin) {
  std::string error;
  if (!commitScene(s, scene, error)) {
    notify(s, "kept the last good surface: " + origin + ": " + error);
    return false;
  }
  s.knownParameters = scene.parameters;
  s.formulaText = scene.formula;
  s.formulaError.clear();
  s.orbit.reset(scene.effectiveCamera(), scene.clip.radius);
  s.animation = Animation{};
  return true;
}

void loadSceneFileIntoViewer(State& s, const std::string& path) {
  try {
    std::vector<std::string> unsupported;
    const Scene scene = loadSceneFile(path, unsupported);
    if (!loadSceneIntoViewer(s, scene, path)) return;
    std::string ignored;
    for (const std::string& k : unsupported) ignored += (ignored.empty() ? "; jsurf keys ignored: " : ", ") + k;
    notify(s, "loaded " + path + ignored);
  } catch (const UserError& e) {
    notify(s, "kept the last good surface: " + e.message);
  }
}

void stepGallery(State& s, int step) {
  if (s.gallery.empty()) return;
  const int n = static_cast<int>(s.gallery.size());
  s.galleryIndex = ((s.galleryIndex < 0 ? 0 : s.galleryIndex + step) % n + n) % n;
  try {
    const std::string& name = s.gallery[static_cast<std::size_t>(s.galleryIndex)];
    loadSceneIntoViewer(s, loadGallerySurface(name), name);
  } catch (const UserError& e) {
    notify(s, e.message);
  }
}

void viewRect(const State& s, int& x, int& y, int& width, int& height) {
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(s.window->window(), &fbw, &fbh);
  x = std::min(kPanelWidth, fbw);
  y = 0;
  width = std::max(0, fbw - x);
  height = std::max(0, fbh);
}

namespace {

RenderRequest requestFor(const State& s, int width, int height, int aa) {
  RenderRequest req;
  req.formula = &s.compiled->tape;
  req.degree = s.compiled->bound.degree;
  req.camera = s.orbit.camera();
  req.clip = s.scene.clip;
  req.clip.radius = s.orbit.clipRadius();
  req.clip.halfExtent = glm::dvec3(req.clip.radius);
  req.shading = s.scene.shading;
  req.width = width;
  req.height = height;
  req.supersampling = aa;
  req.readBack = false;
  return req;
}

} // namespace

Scene currentScene(const State& s) {
  Scene out = s.scene;
  out.camera = s.orbit.camera();
  out.clip.radius = s.orbit.clipRadius();
  out.clip.halfExtent = glm::dvec3(out.clip.radius);
  return out;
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
    s.gpu->render(requestFor(s, iw, ih, full ? s.aa : 1));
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
    if (io.MouseWheel != 0) {
      s.orbit.zoom(io.MouseWheel);
      s.changed();
    }
  }
  if (io.WantCaptureKeyboard) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_R)) {
    s.orbit.reset(s.scene.effectiveCamera(), s.scene.clip.radius);
    s.changed();
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_S)) {
    int n = 1;
    while (std::filesystem::exists("surfcast-view-" + std::to_string(n) + ".png")) ++n;
    takeScreenshot(s, "surfcast-view-" + std::to_string(n) + ".png");
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_F)) s.overlay = !s.overlay;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE)) s.animation.playing = !s.animation.playing && !s.scene.parameters.empty();
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) s.quit = true;
  const int step = ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN) ? 1 : ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP) ? -1 : 0;
  if (step != 0) stepGallery(s, step);
}

void animate(State& s, double dt) {
  Animation& a = s.animation;
  if (!a.playing || s.scene.parameters.empty()) return;
  a.parameter = std::clamp(a.parameter, 0, static_cast<int>(s.scene.parameters.size()) - 1);
  ParameterRange& p = s.scene.parameters[static_cast<std::size_t>(a.parameter)];
  double v = p.value + a.direction * a.speed * (p.max - p.min) * dt;
  if (v > p.max || v < p.min) {
    if (a.bounce) {
      a.direction = -a.direction;
      v = std::clamp(v, p.min, p.max);
    } else {
      v = v > p.max ? p.min : p.max;
    }
  }
  const std::string name = p.name; // setParameter replaces the scene p lives in
  setParameter(s, name, v);
  const ParameterRange* now = findParameter(s.scene, name);
  if (now && now->value != v) {
    // Refused (setParameter said why, e.g. the formula vanishes identically there): playing on
    // would retry the same value every frame and repeat the message.
    a.playing = false;
    notify(s, "animation paused at " + name + " = " + number(now->value) + " (" + number(v) + " was refused)");
  }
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
        img.at(x, height - 1 - y)[c] = c == 3 ? 1.0f : bytes[(static_cast<std::size_t>(y) * width + x) * 4 + c] / 255.0f;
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
    RenderRequest req = requestFor(s, w, h, s.aa);
    req.readBack = true;
    const RenderResult r = s.gpu->render(req);
    const Scene shown = currentScene(s);
    io::writeImage(path, r.color,
               {{"surfcast:scene", sceneToToml(shown)}, {"surfcast:size", std::to_string(w) + "x" + std::to_string(h)},
                {"surfcast:formula", shown.formula}, {"surfcast:degree", std::to_string(s.compiled->bound.degree)},
                {"surfcast:aa", std::to_string(s.aa)}, {"surfcast:renderer", "gpu"}});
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

void saveSceneFile(State& s, const std::string& path) {
  try {
    io::writeTextFile(path, sceneToToml(currentScene(s)));
    notify(s, "saved " + path);
  } catch (const io::IoError& e) {
    notify(s, e.what());
  }
}

} // namespace viewer

int runViewer(const ViewerOptions& options) {
  using namespace viewer;
  State s;
  try {
    s.window = std::make_unique<platform::GlfwWindow>(options.width, options.height, "Surfcast");
    s.gpu = std::make_unique<GpuRenderer>();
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

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr; // no imgui.ini files left in the user's folders
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(s.window->window(), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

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
    animate(s, dt);
    renderIfNeeded(s);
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
    std::printf("viewer: %lld frames drawn, %lld renders, UI %.1f FPS, formula %s, degree %d, last render %.1f ms at %dx%d\n",
                s.framesDrawn, s.rendersDone, ImGui::GetIO().Framerate, s.scene.formula.c_str(),
                s.compiled ? s.compiled->bound.degree : 0, s.lastFrameMs, s.internalWidth, s.internalHeight);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return kExitOk;
}

} // namespace sc::app
