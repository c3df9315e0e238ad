// The viewer's scene actions: edits of the scene on screen (formula, parameters, ranges, scene
// files, the gallery) that either take effect or leave the last good surface on screen with
// the reason in the panel. No window and no GL: tests/viewer_actions_test.cpp runs them on a
// bare State.
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/viewer/viewer_state.h"
#include "core/expr/parser.h"
#include "core/jsurf.h"
#include "io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sc::app::viewer {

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
    if (degree > s.maxDegree) {
      error = "degree " + std::to_string(degree) + " is above what this GL driver draws (" +
              std::to_string(s.maxDegree) + "): `surfcast render` draws it with the CPU renderer";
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
    notify(s, "parameter " + name + " = " + number(value) + ": " + error + "; kept " +
                  number(findParameter(s.scene, name)->value));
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

Scene currentScene(const State& s) {
  Scene out = s.scene;
  out.camera = s.orbit.camera();
  out.clip.radius = s.orbit.clipRadius();
  out.clip.halfExtent = glm::dvec3(out.clip.radius);
  return out;
}

void animateParameter(State& s, double dt) {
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

// By the extension: .jsurf for SURFER (core/jsurf.h), else a Surfcast scene file (TOML).
void saveSceneFile(State& s, const std::string& path) {
  try {
    const bool jsurf = path.size() >= 6 && path.compare(path.size() - 6, 6, ".jsurf") == 0;
    io::writeTextFile(path, jsurf ? sceneToJsurf(currentScene(s)) : sceneToToml(currentScene(s)));
    notify(s, "saved " + path);
  } catch (const io::IoError& e) {
    notify(s, e.what());
  } catch (const std::invalid_argument& e) {
    notify(s, "not saved: " + path + ": " + e.what());
  }
}

} // namespace sc::app::viewer
