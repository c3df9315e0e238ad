// The viewer's scene actions: edits of the scene on screen (formula, parameters, ranges, scene
// files, the gallery) that either take effect or leave the last good surface on screen with
// the reason in the panel. No window and no GL: tests/viewer_actions_test.cpp runs them on a
// bare State.
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/viewer/viewer_state.h"
#include "core/expr/parser.h"
#include "core/jsurf.h"
#include "core/pick.h"
#include "io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sc::app::viewer {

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
    const int degree = compiled.degree;
    if (degree > s.maxDegree) {
      error = "degree " + std::to_string(degree) + " is above what this GL driver draws (" +
              std::to_string(s.maxDegree) + "): `surfcast render` draws it with the CPU renderer";
      return false;
    }
    s.scene = candidate;
    s.selected = std::clamp(s.selected, 0, candidate.surfaceCount() - 1);
    for (const ParameterRange& p : candidate.parametersOf(s.selected)) rememberParameter(s.knownParameters, p);
    s.compiled = std::move(compiled);
    if (!s.compiledDegrees.count(degree)) s.pendingCompileDegree = degree;
    s.changed();
    return true;
  } catch (const expr::FormulaError& e) {
    error = e.describe(candidate.surface(std::min(s.selected, candidate.surfaceCount() - 1)).formula);
  } catch (const UserError& e) {
    error = e.message;
  }
  return false;
}

// A parameter of the surface being edited.
ParameterRange* findParameter(Scene& scene, int surface, const std::string& name) {
  for (ParameterRange& p : scene.parametersOf(surface))
    if (p.name == name) return &p;
  return nullptr;
}

std::string parameterList(const Scene& scene, int surface) {
  std::string names;
  for (const ParameterRange& p : scene.parametersOf(surface)) names += (names.empty() ? "" : ", ") + p.name;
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
  candidate.formulaOf(s.selected) = text;
  if (s.selected < static_cast<int>(candidate.formulaOrigins.size()))
    candidate.formulaOrigins[static_cast<std::size_t>(s.selected)].clear(); // typed here, not read from the file
  std::string error;
  try {
    // One slider per identifier of the formula: known ones keep their value and range (also
    // across an edit that passed through a typo), new ones start at 1 in [0, 2].
    std::vector<ParameterRange>& parameters = candidate.parametersOf(s.selected);
    parameters = formulaParameters(text, s.knownParameters);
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
  ParameterRange* p = findParameter(candidate, s.selected, name);
  if (!p) {
    notify(s, "no parameter '" + name + "' in this formula (it has: " + parameterList(s.scene, s.selected) + ")");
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
    notify(s, "parameter " + name + " = " + number(value) + ": " + error + "; kept " +
                  number(findParameter(s.scene, s.selected, name)->value));
}

void setParameterRange(State& s, const std::string& name, double min, double max) {
  ParameterRange* p = findParameter(s.scene, s.selected, name);
  if (!p) {
    notify(s, "no parameter '" + name + "' in this formula (it has: " + parameterList(s.scene, s.selected) + ")");
    return;
  }
  if (!(std::isfinite(min) && std::isfinite(max) && min < max)) {
    notify(s, "range of " + name + " [" + number(min) + ", " + number(max) + "]: needs finite MIN < MAX; kept [" +
                  number(p->min) + ", " + number(p->max) + "]");
    return;
  }
  p->min = min;
  p->max = max;
  rememberParameter(s.knownParameters, *p);
  if (p->value < min || p->value > max) setParameter(s, name, std::clamp(p->value, min, max));
}

bool loadSceneIntoViewer(State& s, const Scene& scene, const std::string& origin) {
  std::string error;
  const int selected = s.selected;
  s.selected = 0;
  if (!commitScene(s, scene, error)) {
    s.selected = selected;
    const bool placed = error.rfind(origin + ":", 0) == 0; // the formula's FILE:LINE is there already
    notify(s, "kept the last good surface: " + (placed ? error : origin + ": " + error));
    return false;
  }
  s.knownParameters = scene.parameters;
  s.formulaText = scene.formula;
  s.formulaError.clear();
  s.orbit.reset(scene.effectiveCamera(), scene.clip.radius, scene.clip.center);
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

Scene currentScene(const State& s) { return viewedScene(s.scene, s.orbit); }

void animateParameter(State& s, double dt) {
  Animation& a = s.animation;
  std::vector<ParameterRange>& parameters = s.scene.parametersOf(s.selected);
  if (!a.playing || parameters.empty()) return;
  a.parameter = std::clamp(a.parameter, 0, static_cast<int>(parameters.size()) - 1);
  ParameterRange& p = parameters[static_cast<std::size_t>(a.parameter)];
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
  const ParameterRange* now = findParameter(s.scene, s.selected, name);
  if (now && now->value != v) {
    // Refused (setParameter said why, e.g. the formula vanishes identically there): playing on
    // would retry the same value every frame and repeat the message.
    a.playing = false;
    notify(s, "animation paused at " + name + " = " + number(now->value) + " (" + number(v) + " was refused)");
  }
}

void selectSurface(State& s, int surface) {
  if (surface < 0 || surface >= s.scene.surfaceCount()) {
    notify(s, "no surface " + std::to_string(surface + 1) + " (the scene has " +
                  std::to_string(s.scene.surfaceCount()) + ")");
    return;
  }
  s.selected = surface;
  s.formulaText = s.scene.formulaOf(surface);
  s.formulaError.clear();
  s.animation = Animation{};
  for (const ParameterRange& p : s.scene.parametersOf(surface)) rememberParameter(s.knownParameters, p);
}

namespace {

// Commits candidate, or keeps the scene on screen and says why.
void commitOrSay(State& s, const Scene& candidate, const std::string& what) {
  std::string error;
  if (!commitScene(s, candidate, error)) notify(s, what + ": " + error + "; kept the last good scene");
}

// The front colours of added surfaces, in turn (as --formula's second, third, ...).
const glm::dvec3 kAddedColors[] = {{0.30, 0.75, 0.70}, {0.85, 0.30, 0.30}, {0.60, 0.45, 0.85}, {0.70, 0.80, 0.30}};

} // namespace

void addSurface(State& s) {
  if (s.scene.surfaceCount() >= kMaxSurfaces) {
    notify(s, "a scene holds at most " + std::to_string(kMaxSurfaces) + " surfaces: remove one first");
    return;
  }
  Scene candidate = s.scene;
  SceneSurface added{"x^2+y^2+z^2-1", {}, candidate.shading.front, candidate.shading.back, 0.5, true};
  added.front.color = kAddedColors[candidate.moreSurfaces.size() % std::size(kAddedColors)];
  candidate.moreSurfaces.push_back(added);
  commitOrSay(s, candidate, "adding a surface");
  if (s.scene.surfaceCount() == candidate.surfaceCount()) selectSurface(s, s.scene.surfaceCount() - 1);
}

void removeSurface(State& s, int surface) {
  if (s.scene.surfaceCount() == 1) {
    notify(s, "the scene's only surface stays: edit its formula instead");
    return;
  }
  if (surface < 0 || surface >= s.scene.surfaceCount()) return;
  Scene candidate = s.scene;
  candidate.removeSurface(surface);
  commitOrSay(s, candidate, "removing surface " + std::to_string(surface + 1));
  selectSurface(s, std::min(s.selected, s.scene.surfaceCount() - 1));
}

void setSurfaceVisible(State& s, int surface, bool visible) {
  if (surface < 0 || surface >= s.scene.surfaceCount()) return;
  Scene candidate = s.scene;
  SceneSurface f = candidate.surface(surface);
  f.visible = visible;
  candidate.setSurface(surface, f);
  commitOrSay(s, candidate, visible ? "showing a surface" : "hiding a surface");
}

void setSurfaceOpacity(State& s, int surface, double opacity) {
  if (surface < 0 || surface >= s.scene.surfaceCount()) return;
  if (!(opacity >= 0.0 && opacity <= 1.0)) {
    notify(s, "opacity " + number(opacity) + ": must be in 0..1 (1: opaque); kept " +
                  number(s.scene.surface(surface).opacity));
    return;
  }
  Scene candidate = s.scene;
  SceneSurface f = candidate.surface(surface);
  f.opacity = opacity;
  candidate.setSurface(surface, f);
  commitOrSay(s, candidate, "opacity");
}

void setSurfaceColors(State& s, int surface, const glm::dvec3& front, const glm::dvec3& back) {
  if (surface < 0 || surface >= s.scene.surfaceCount()) return;
  SceneSurface f = s.scene.surface(surface);
  f.front.color = front;
  f.back.color = back;
  s.scene.setSurface(surface, f); // colours need no new compile
  s.changed();
}

std::optional<glm::dvec3> surfaceUnder(const State& s, double u, double v) {
  if (!s.compiled || !(u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0)) return std::nullopt;
  int x, y, w, h;
  viewRect(s, x, y, w, h);
  const Scene scene = currentScene(s);
  try {
    const FrustumMap map(scene.effectiveCamera(), scene.clip, static_cast<double>(std::max(w, 1)) / std::max(h, 1));
    return surfacePointAt(s.compiled->tape, map, u, v);
  } catch (const CameraError&) {
    return std::nullopt;
  }
}

void zoomToward(State& s, double u, double v, double steps) {
  const std::optional<glm::dvec3> point = surfaceUnder(s, u, v);
  if (point) s.orbit.zoomAbout(*point, steps);
  else s.orbit.zoom(steps); // no surface under the cursor: about the ball's centre, as before
  s.changed();
}

void recentreOn(State& s, double u, double v) {
  const std::optional<glm::dvec3> point = surfaceUnder(s, u, v);
  if (!point) {
    notify(s, "no surface under the cursor to centre on");
    return;
  }
  s.orbit.recentre(*point);
  s.changed();
}

RenderRequest viewRequest(const State& s, int width, int height, int aa) {
  RenderRequest req = sceneRequest(currentScene(s), *s.compiled, width, height);
  req.supersampling = aa;
  req.readBack = false;
  return req;
}

// By the extension: .jsurf for SURFER (core/jsurf.h), else a Surfcast scene file (TOML).
void saveSceneFile(State& s, const std::string& path) {
  try {
    const bool jsurf = path.size() >= 6 && path.compare(path.size() - 6, 6, ".jsurf") == 0;
    if (jsurf && s.scene.layered()) {
      notify(s, "not saved: " + path + ": SURFER's .jsurf holds one opaque surface, this scene has " +
                    std::to_string(s.scene.surfaceCount()) + " (or a translucent one): save it as .toml");
      return;
    }
    io::writeTextFile(path, jsurf ? sceneToJsurf(currentScene(s)) : sceneToToml(currentScene(s)));
    notify(s, "saved " + path);
  } catch (const io::IoError& e) {
    notify(s, e.what());
  } catch (const std::invalid_argument& e) {
    notify(s, "not saved: " + path + ": " + e.what());
  }
}

} // namespace sc::app::viewer
