// A scene: the formula with its parameters, how to look at it and how to shade it.
// Loaded from TOML scene files (assets/surfaces/*.toml; format in assets/README.md).
#pragma once

#include "core/camera.h"
#include "core/expr/polynomial.h"
#include "core/shading.h"

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sc {

struct ParameterRange {
  std::string name;
  double value = 0.0;
  double min = 0.0;
  double max = 1.0;
};

// A surface of a scene after the first: its own formula, parameter values, two-sided material
// and opacity. The first surface is the scene's own formula, parameters, shading.front/back and
// opacity, so that a one-surface scene reads as it always did.
struct SceneSurface {
  std::string formula;
  std::vector<ParameterRange> parameters;
  Material front, back;
  double opacity = 1.0;
  bool visible = true;

  expr::ParameterMap parameterValues() const;
};

// The most surfaces a scene holds (scene files' [[surface]] tables, --formula repeated): nine, as
// surf draws (surface .. surface9).
inline constexpr int kMaxSurfaces = 9;

struct Scene {
  std::string name;  // command-line name, e.g. barth-sextic
  std::string title; // human title
  std::string formula;
  std::vector<ParameterRange> parameters;
  double opacity = 1.0;                   // of the first surface, 0..1
  bool visible = true;                    // of the first surface (the viewer's hide)
  std::vector<SceneSurface> moreSurfaces; // surfaces 2..kMaxSurfaces, in scene order
  bool intersectionLines = false;         // a thin dark line where two surfaces meet
  ClipVolume clip;
  std::optional<Camera> camera; // default: defaultCamera(clip)
  ShadingModel shading = ShadingModel::standard();
  std::string description;
  std::string source;
  // Where surface i's formula was read ("FILE:LINE"), so that its errors say where; empty (or
  // missing) for one typed on the command line or in the viewer.
  std::vector<std::string> formulaOrigins;

  expr::ParameterMap parameterValues() const;
  // The names a parameter value may be given for: those the scene declares and the free names of
  // its formulas (x, y, z, constants and functions aside), sorted, once each. A formula that does
  // not parse adds none (its error comes when it is compiled).
  std::vector<std::string> parameterNames() const;
  // The free names of its formulas alone, sorted, once each (parameterNames without the declared).
  std::vector<std::string> formulaParameterNames() const;
  // Sets (or adds) a parameter value, keeping its range, in every surface.
  void setParameter(const std::string& name, double value);
  Camera effectiveCamera() const { return camera ? *camera : defaultCamera(clip); }

  int surfaceCount() const { return 1 + static_cast<int>(moreSurfaces.size()); }
  // Surface i in scene order (0: the scene's own fields), as a copy.
  SceneSurface surface(int i) const;
  // Writes surface i back (0: into the scene's own fields).
  void setSurface(int i, const SceneSurface& surface);
  // Surface i's formula and parameters in place (0: the scene's own).
  std::string& formulaOf(int i) { return i == 0 ? formula : moreSurfaces.at(static_cast<std::size_t>(i - 1)).formula; }
  std::vector<ParameterRange>& parametersOf(int i) {
    return i == 0 ? parameters : moreSurfaces.at(static_cast<std::size_t>(i - 1)).parameters;
  }
  const std::vector<ParameterRange>& parametersOf(int i) const {
    return i == 0 ? parameters : moreSurfaces.at(static_cast<std::size_t>(i - 1)).parameters;
  }
  std::string formulaOrigin(int i) const {
    return i >= 0 && i < static_cast<int>(formulaOrigins.size()) ? formulaOrigins[static_cast<std::size_t>(i)] : "";
  }
  // Removes surface i (the next one becomes the first where i is 0); the last one stays.
  void removeSurface(int i);
  // Whether the scene needs the compositing renderers: several surfaces or one not opaque.
  bool layered() const { return !moreSurfaces.empty() || opacity < 1.0; }
};

// One parameter per identifier of `formula` other than x, y, z, in the order the formula names
// them: those in `known` keep their value and range, new ones start at 1 in [0, 2]. The viewer
// and the web page rebuild a typed formula's sliders so, and drop those it no longer names (a
// scene file that declares an unused parameter is refused). Throws expr::FormulaError where
// the formula does not parse.
std::vector<ParameterRange> formulaParameters(const std::string& formula, const std::vector<ParameterRange>& known);

// Puts p into `known` (replacing the one of its name): the last value and range of every
// parameter seen, for formulaParameters.
void rememberParameter(std::vector<ParameterRange>& known, const ParameterRange& p);

// An error in a scene file, with file and line.
class SceneError : public std::runtime_error {
public:
  SceneError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + what) {}
};

// Throws SceneError where scene declares a parameter none of its formulas uses (a typo, or a
// value that would be saved and never drawn); line(name) gives the declaration's line.
void checkDeclaredParameters(const Scene& scene, const std::string& file,
                             const std::function<int(const std::string&)>& line);

// Throws SceneError (syntax errors, unknown keys, wrong types: with file:line) or
// std::ios_base::failure when the file cannot be read.
Scene loadScene(const std::string& path);
Scene parseScene(const std::string& text, const std::string& fileName);

// The scene as a scene file (TOML) that parseScene reads back to the same scene; images carry
// it in their metadata so that `surfcast render --from IMAGE` reproduces them.
std::string sceneToToml(const Scene& scene);

// The compact test formula of exact degree d, used by the benchmark's degree sweep and the
// tests: x + y + z for d = 1, the unit sphere for d = 2, else x^d + y^d + z^d + xyz - 1 (a
// closed surface inside the clip sphere 1.5 at every degree).
std::string compactTestFormula(int d);
// That formula as a scene named compact-D, clip sphere 1.5, the default camera.
Scene compactTestScene(int d);

} // namespace sc
