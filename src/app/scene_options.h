// Command-line options that choose and adjust a scene, shared by the commands that render.
#pragma once

#include "core/expr/polynomial.h"
#include "core/expr/tape.h"
#include "app/scene_compile.h"
#include "core/scene.h"
#include "io/image_io.h"
#include "render/render_types.h"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace sc::app {

struct SceneOptions {
  std::string target;                   // gallery name or scene file path (positional)
  std::vector<std::string> formulas;    // --formula, repeatable: one surface each
  CLI::Option* formulaOption = nullptr; // whether --formula was given, even as ''
  bool formulaGiven() const { return !formulas.empty() || (formulaOption && formulaOption->count() > 0); }
  std::vector<double> opacities; // --opacity: once for all surfaces or once per surface
  int layers = kDefaultLayers;   // --layers K: crossings per ray composited (and in --aov roots)
  CLI::Option* layersOption = nullptr;
  bool lines = false; // --lines: intersection lines (Scene::intersectionLines)
  std::string sceneFile;
  std::vector<std::string> params; // NAME=VALUE
  std::string size = "512x512";
  bool sizeGiven = false;
  std::string eye, lookAt, up; // X,Y,Z
  std::optional<double> fov, ortho;
  std::string clip; // sphere:R | box:R | none
  std::string from; // --from IMAGE: the scene and size recorded in an image's metadata
  mutable std::optional<std::vector<std::pair<std::string, std::string>>> m_recorded;

  void addTo(CLI::App& cmd);
  // The scene with every option applied. Throws UserError.
  Scene resolve() const;
  // The anti-aliasing recorded in the --from image (surfcast:aa), or fallback.
  int recordedAntialiasing(int fallback) const;
  // With --from and no --layers: the layers recorded in the image (surfcast:layers).
  void applyRecordedLayers();
  // The integer setting KEY recorded in the --from image when it lies in lo..hi, else fallback.
  int recordedSetting(const std::string& key, int lo, int hi, int fallback) const;
  // The --from image's metadata, read once (scene, size and anti-aliasing all come from it).
  const std::vector<std::pair<std::string, std::string>>& recordedMetadata() const;
  // Parses --size (checked against the renderer's limits). Throws UserError.
  void imageSize(int& width, int& height) const;
};

// A scene file's kind: by its extension (.toml, .jsurf, .pic), else by its content (Singular's
// surfer() writes a .jsurf without an extension): jsurf's properties, surf's statements, TOML.
enum class SceneFileKind { Toml, Jsurf, SurfScript };
SceneFileKind sceneFileKind(const std::string& file);
// Whether a command's surface argument names a scene file (an extension above, or a file that
// exists) rather than a gallery surface.
bool isSceneFile(const std::string& target);

// A scene file: TOML, SURFER's .jsurf, or a surf script (its last surface drawn, in surf's
// view and look); the .jsurf keys Surfcast ignores are added to unsupported. Throws UserError
// (2: FILE:LINE: what; 3: unreadable).
Scene loadSceneFile(const std::string& file, std::vector<std::string>& unsupported);

// What an image records of its render (PNG text chunks, EXR attributes): the scene as a scene
// file, so that `surfcast render --from IMAGE` reproduces it, its size and anti-aliasing, and
// readable summaries. scene.camera is the camera used (effectiveCamera where unset).
io::Metadata renderMetadata(const Scene& scene, int degree, int width, int height, int aa, const std::string& renderer,
                            int layers = kDefaultLayers);

// Throws UserError (2) where scene has no parameter called name (Scene::parameterNames), naming
// those it has; what is the option that gave it (--param 'RR=5').
void checkParameterName(const Scene& scene, const std::string& name, const std::string& what);

// name as a plain file name in the current folder: '/', '\\' and control characters become '_',
// and so does a leading dot (no hidden file, no "..": a scene's name may come from an image's
// metadata or a file someone else wrote); "surface" where it is empty; at most 200 bytes.
std::string plainFileName(const std::string& name);

// name=value;... and similar strings recorded in image metadata to reproduce a render.
std::string describeParameters(const Scene& scene);
std::string describeCamera(const Camera& camera);
std::string describeClip(const ClipVolume& clip);

} // namespace sc::app
