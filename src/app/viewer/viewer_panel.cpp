// The viewer's side panel (Dear ImGui): formula, parameters, gallery, look, view, scene files,
// help; and the frame-time overlay.
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/viewer/viewer_state.h"
#include "io/image_io.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace sc::app::viewer {
namespace {

// The scene's surfaces: select one to edit (formula, parameters, colours below), hide, remove,
// set its opacity; add a translucent sphere to start a new one from.
void surfaceSection(State& s) {
  if (!ImGui::CollapsingHeader("Surfaces", s.scene.surfaceCount() > 1 ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
  int remove = -1;
  for (int i = 0; i < s.scene.surfaceCount(); ++i) {
    const SceneSurface f = s.scene.surface(i);
    ImGui::PushID(1000 + i);
    bool visible = f.visible;
    if (ImGui::Checkbox("##visible", &visible)) setSurfaceVisible(s, i, visible);
    ImGui::SameLine();
    std::string label = std::to_string(i + 1) + ": " + f.formula.substr(0, 28) + (f.formula.size() > 28 ? "..." : "");
    if (ImGui::Selectable(label.c_str(), i == s.selected, 0, ImVec2(220, 0))) selectSurface(s, i);
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) remove = i;
    float opacity = static_cast<float>(f.opacity);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderFloat("##opacity", &opacity, 0.0f, 1.0f, "opacity %.2f")) setSurfaceOpacity(s, i, opacity);
    ImGui::PopID();
  }
  if (remove >= 0) removeSurface(s, remove);
  if (s.scene.surfaceCount() > 1 && ImGui::Checkbox("intersection lines", &s.scene.intersectionLines)) s.changed();
  if (ImGui::Button("Add surface")) addSurface(s);
  ImGui::SameLine();
  ImGui::TextDisabled("the editor below edits surface %d", s.selected + 1);
}

void formulaSection(State& s) {
  ImGui::TextUnformatted("Formula  f(x,y,z) = 0");
  ImGui::PushItemWidth(-1);
  if (ImGui::InputTextMultiline("##formula", &s.formulaText, ImVec2(-1, 90))) applyFormula(s, s.formulaText);
  ImGui::PopItemWidth();
  if (!s.formulaError.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", s.formulaError.c_str());
    ImGui::PopStyleColor();
    ImGui::TextDisabled("(showing the last good surface)");
  }
  if (s.compiled && s.scene.surfaceCount() == 1)
    ImGui::Text("degree %d%s", s.compiled->degree, s.compiled->bound.degreeExact ? "" : " (bound)");
  else if (s.compiled)
    ImGui::Text("highest degree of the surfaces %d (each surface's G is computed at it)", s.compiled->degree);
}

void parameterSection(State& s) {
  const std::vector<ParameterRange>& parameters = s.scene.parametersOf(s.selected);
  if (parameters.empty() || !ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) return;
  for (std::size_t i = 0; i < s.scene.parametersOf(s.selected).size(); ++i) {
    const ParameterRange p = s.scene.parametersOf(s.selected)[i]; // a copy: the edits below replace the scene
    ImGui::PushID(static_cast<int>(i));
    float v = static_cast<float>(p.value);
    if (ImGui::SliderFloat(p.name.c_str(), &v, static_cast<float>(p.min), static_cast<float>(p.max)))
      setParameter(s, p.name, v);
    // Enter applies the range, so one typed digit by digit is checked once, when complete.
    float range[2] = {static_cast<float>(p.min), static_cast<float>(p.max)};
    if (ImGui::InputFloat2("range", range, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue))
      setParameterRange(s, p.name, range[0], range[1]);
    ImGui::PopID();
  }
  Animation& a = s.animation;
  ImGui::Checkbox("animate (Space)", &a.playing);
  if (s.scene.parametersOf(s.selected).size() > 1) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    std::vector<const char*> names;
    for (const ParameterRange& p : s.scene.parametersOf(s.selected)) names.push_back(p.name.c_str());
    ImGui::Combo("##animated", &a.parameter, names.data(), static_cast<int>(names.size()));
  }
  float speed = static_cast<float>(a.speed);
  if (ImGui::SliderFloat("speed", &speed, 0.01f, 2.0f, "%.2f ranges/s")) a.speed = speed;
  ImGui::Checkbox("bounce (else loop)", &a.bounce);
}

constexpr int kThumbnail = 40;

// The gallery's generated images (screenshots/gallery/NAME.png, made by scripts/screenshots),
// shrunk to thumbnails; a few per frame so opening the gallery never stalls the window.
void loadSomeThumbnails(State& s) {
  s.thumbnails.resize(s.gallery.size());
  for (int budget = 2; budget > 0 && s.thumbnailsTried < s.gallery.size(); --budget, ++s.thumbnailsTried) {
    const std::string path = shareDirectory() + "/screenshots/gallery/" + s.gallery[s.thumbnailsTried] + ".png";
    if (!std::filesystem::exists(path)) continue;
    try {
      const Image full = io::readImage(path);
      const int step = std::max(1, std::min(full.width, full.height) / kThumbnail);
      Image small(kThumbnail, kThumbnail);
      for (int y = 0; y < kThumbnail; ++y)
        for (int x = 0; x < kThumbnail; ++x) {
          const float* src = full.at(std::min(full.width - 1, x * step), std::min(full.height - 1, y * step));
          // Texture rows run bottom-up.
          std::copy(src, src + 4, small.at(x, kThumbnail - 1 - y));
        }
      s.thumbnails[s.thumbnailsTried] = gl::makeFloatTexture(GL_RGBA32F, kThumbnail, kThumbnail, small.pixels.data());
    } catch (const std::exception&) {
      // A missing or unreadable thumbnail only leaves the entry without one.
    }
  }
}

void gallerySection(State& s) {
  if (s.showGallery) ImGui::SetNextItemOpen(true);
  if (!ImGui::CollapsingHeader("Gallery")) return;
  loadSomeThumbnails(s);
  ImGui::BeginChild("##gallery", ImVec2(-1, 220), true);
  for (std::size_t i = 0; i < s.gallery.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    if (i < s.thumbnails.size() && s.thumbnails[i]) {
      const auto id = reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(s.thumbnails[i].id()));
      ImGui::Image(id, ImVec2(kThumbnail, kThumbnail), ImVec2(0, 1), ImVec2(1, 0));
    } else {
      ImGui::Dummy(ImVec2(kThumbnail, kThumbnail));
    }
    ImGui::SameLine();
    if (ImGui::Selectable(s.gallery[i].c_str(), static_cast<int>(i) == s.galleryIndex, 0, ImVec2(0, kThumbnail))) {
      s.galleryIndex = static_cast<int>(i);
      try {
        loadSceneIntoViewer(s, loadGallerySurface(s.gallery[i]), s.gallery[i]);
      } catch (const UserError& e) {
        notify(s, e.message);
      }
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
  ImGui::TextDisabled("Page Up / Page Down: previous / next");
}

bool color3(const char* label, glm::dvec3& c) {
  float f[3] = {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)};
  if (!ImGui::ColorEdit3(label, f)) return false;
  c = {f[0], f[1], f[2]};
  return true;
}

void lookSection(State& s) {
  if (!ImGui::CollapsingHeader("Look")) return;
  ShadingModel& m = s.scene.shading;
  const SceneSurface selected = s.scene.surface(s.selected);
  glm::dvec3 front = selected.front.color, back = selected.back.color;
  const bool colors = color3("front", front) | color3("back", back);
  if (colors) setSurfaceColors(s, s.selected, front, back);
  bool changed = false;
  glm::dvec3 bg(m.background);
  if (color3("background", bg)) {
    m.background = glm::dvec4(bg, m.background.a);
    changed = true;
  }
  for (std::size_t i = 0; i < m.lights.size(); ++i) {
    ImGui::PushID(static_cast<int>(100 + i));
    char label[32];
    std::snprintf(label, sizeof label, "light %zu", i + 1);
    changed |= color3(label, m.lights[i].color);
    float dir[3] = {static_cast<float>(m.lights[i].direction.x), static_cast<float>(m.lights[i].direction.y),
                    static_cast<float>(m.lights[i].direction.z)};
    if (ImGui::DragFloat3("direction", dir, 0.02f, -2.0f, 2.0f)) {
      m.lights[i].direction = {dir[0], dir[1], dir[2]};
      changed = true;
    }
    ImGui::PopID();
  }
  if (changed) s.changed();
}

// The singular points' toggle, what the search has found (or how far it is), and the legend.
void singularSection(State& s) {
  if (s.showSingular) ImGui::SetNextItemOpen(true, ImGuiCond_Once); // turned on by a script
  if (!ImGui::CollapsingHeader("Singular points")) return;
  ImGui::Checkbox("show singular points", &s.showSingular);
  if (!s.showSingular) return;
  ImGui::TextWrapped("%s", s.singularStatus.c_str());
  const auto legend = [](const char* name, SingularKind kind, bool curve) {
    const glm::vec3 c = singularColor(kind, curve);
    ImGui::TextColored(ImVec4(c.r, c.g, c.b, 1.0f), "%s", name);
  };
  legend("node", SingularKind::Node, false);
  ImGui::SameLine();
  legend("isolated", SingularKind::Isolated, false);
  ImGui::SameLine();
  legend("cusp", SingularKind::Cusp, false);
  ImGui::SameLine();
  legend("degenerate", SingularKind::Degenerate, false);
  ImGui::SameLine();
  legend("curve", SingularKind::Node, true);
  ImGui::TextWrapped("A disc where the point is visible, a ring where the surface hides it.");
}

void viewSection(State& s) {
  if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
  Camera base = s.scene.effectiveCamera();
  int projection = base.projection == Projection::Perspective ? 0 : 1;
  bool changed = ImGui::Combo("projection", &projection, "perspective\0orthographic\0");
  float fov = static_cast<float>(base.fovYDegrees);
  if (projection == 0) changed |= ImGui::SliderFloat("field of view", &fov, 5.0f, 120.0f, "%.0f deg");
  int shape = s.scene.clip.shape == ClipShape::Sphere ? 0 : s.scene.clip.shape == ClipShape::Box ? 1 : 2;
  if (ImGui::Combo("clip", &shape, "sphere\0box\0none\0")) {
    s.scene.clip.shape = shape == 0 ? ClipShape::Sphere : shape == 1 ? ClipShape::Box : ClipShape::None;
    s.changed();
  }
  float radius = static_cast<float>(s.orbit.clipRadius());
  if (ImGui::SliderFloat("clip radius (wheel)", &radius, 1e-9f, 50.0f, "%.3g", ImGuiSliderFlags_Logarithmic) &&
      radius > 0) {
    s.orbit.zoom(std::log(radius / s.orbit.clipRadius()) / std::log(0.9));
    s.changed();
  }
  if (changed) {
    // The projection belongs to the scene's camera: the view restarts from its default framing.
    Camera cam = defaultCamera(s.scene.clip, projection == 0 ? Projection::Perspective : Projection::Orthographic, fov);
    cam.pixelGrid = base.pixelGrid; // a SURFER file stays on jsurf's grid
    s.scene.camera = cam;
    s.orbit.reset(cam, s.scene.clip.radius, s.scene.clip.center);
    s.changed();
  }
  if (ImGui::SliderInt("anti-aliasing at rest", &s.aa, 1, 4, "%d per axis")) s.changed();
  float fps = static_cast<float>(s.targetFps);
  if (ImGui::SliderFloat("target FPS while moving", &fps, 5.0f, 60.0f, "%.0f")) s.targetFps = fps;
  if (ImGui::Button("Reset view (R)")) {
    s.orbit.reset(s.scene.effectiveCamera(), s.scene.clip.radius, s.scene.clip.center);
    s.changed();
  }
}

void fileSection(State& s) {
  if (!ImGui::CollapsingHeader("Scene file")) return;
  ImGui::InputText("path", &s.scenePath);
  ImGui::TextDisabled("NAME.toml: Surfcast; NAME.jsurf: SURFER");
  if (ImGui::Button("Save")) saveSceneFile(s, s.scenePath);
  ImGui::SameLine();
  if (ImGui::Button("Load")) loadSceneFileIntoViewer(s, s.scenePath);
}

void helpSection(State& s) {
  if (!ImGui::CollapsingHeader("Help", s.showHelp ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
  ImGui::TextWrapped("Drag: rotate. Right or middle drag: pan. Wheel: zoom toward the surface under the cursor "
                     "(the visible ball). Double click: centre on it.\n"
                     "R reset view, S save screenshot (PNG with the scene in its metadata), F frame-time overlay, "
                     "Space animate, Page Up/Down previous/next gallery surface, Esc quit.");
}

} // namespace

void drawPanel(State& s) {
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(s.window->window(), &fbw, &fbh);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kPanelWidth), static_cast<float>(std::max(fbh, 1))));
  ImGui::Begin("Surfcast", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::Text("%s", s.scene.title.empty() ? s.scene.name.c_str() : s.scene.title.c_str());
  surfaceSection(s);
  formulaSection(s);
  parameterSection(s);
  gallerySection(s);
  singularSection(s);
  viewSection(s);
  lookSection(s);
  fileSection(s);
  helpSection(s);
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
  ImGui::End();
}

void drawOverlay(const State& s) {
  if (!s.overlay && s.pendingCompileDegree < 0) return;
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(kPanelWidth) + 10, 10));
  ImGui::SetNextWindowBgAlpha(0.5f);
  ImGui::Begin("overlay", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  if (s.pendingCompileDegree >= 0) ImGui::Text("compiling shaders for degree %d ...", s.pendingCompileDegree);
  if (s.overlay) {
    ImGui::Text("%.1f FPS  (UI)", ImGui::GetIO().Framerate);
    ImGui::Text("render %.1f ms at %dx%d%s", s.lastFrameMs, s.internalWidth, s.internalHeight,
                s.refined ? " (refined)" : "");
    ImGui::Text("rays redone on the CPU %.2f%%", 100.0 * s.lastCpuShare);
    if (s.showSingular) ImGui::Text("singular points: %s", s.singularStatus.c_str());
  }
  ImGui::End();
}

} // namespace sc::app::viewer
