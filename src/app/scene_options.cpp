#include "app/scene_options.h"

#include "app/exit_codes.h"
#include "app/gallery.h"
#include "core/expr/parser.h"
#include "core/jsurf.h"
#include "core/number_text.h"
#include "core/surf_script.h"
#include "io/image_io.h"
#include "render/cpu/cpu_renderer.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sc::app {
namespace {

constexpr double kDefaultFormulaRadius = 2.0; // clip sphere for a typed --formula
// Front colours of the second, third, ... --formula surface (the first keeps the standard
// orange), so that surfaces tell apart: blue-green, red, violet, yellow-green.
const std::array<glm::dvec3, 4> kMoreSurfaceColors{
    glm::dvec3{0.30, 0.75, 0.70}, {0.85, 0.30, 0.30}, {0.60, 0.45, 0.85}, {0.70, 0.80, 0.30}};

bool parseNumber(std::string_view s, double& out) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

glm::dvec3 parseVector(const std::string& text, const char* option) {
  glm::dvec3 v;
  std::stringstream ss(text);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3 || !parseNumber(part, v[n]))
      throw UserError{kExitBadInput, std::string(option) + " '" + text + "': expected three numbers X,Y,Z"};
    ++n;
  }
  if (n != 3) throw UserError{kExitBadInput, std::string(option) + " '" + text + "': expected three numbers X,Y,Z"};
  return v;
}

// The metadata value KEY of an image written by surfcast render, or "".
std::string metadataValue(const io::Metadata& m, const std::string& key) {
  for (const auto& [k, v] : m)
    if (k == key) return v;
  return "";
}

Scene sceneFromImage(const std::string& path, const io::Metadata& metadata) {
  const std::string text = metadataValue(metadata, "surfcast:scene");
  if (text.empty())
    throw UserError{kExitBadInput,
                    path +
                        " has no Surfcast metadata (surfcast:scene): --from needs an image written by surfcast render"};
  try {
    return parseScene(text, path + " (surfcast:scene)");
  } catch (const SceneError& e) {
    throw UserError{kExitBadInput, e.what()};
  }
}

std::string joined(const std::vector<std::string>& words) {
  std::string list;
  for (const std::string& w : words) list += (list.empty() ? "" : ", ") + w;
  return list;
}

Scene baseScene(const SceneOptions& o) {
  const int sources = !o.target.empty() + o.formulaGiven() + !o.sceneFile.empty() + !o.from.empty();
  if (sources > 1)
    throw UserError{kExitBadInput, "give one of a gallery name, --formula, --scene or --from, not several"};
  if (!o.from.empty()) return sceneFromImage(o.from, o.recordedMetadata());
  const std::string file = !o.sceneFile.empty() || !isSceneFile(o.target) ? o.sceneFile : o.target;
  if (!file.empty()) {
    std::vector<std::string> unsupported;
    Scene s = loadSceneFile(file, unsupported);
    if (!unsupported.empty())
      std::fprintf(stderr, "surfcast: %s: jsurf keys not supported, ignored: %s\n", file.c_str(),
                   joined(unsupported).c_str());
    return s;
  }
  if (o.formulaGiven()) { // an explicitly empty one too: the compiler reports it
    if (o.formulas.size() > static_cast<std::size_t>(kMaxSurfaces))
      throw UserError{kExitBadInput, std::to_string(o.formulas.size()) + " --formula options: a scene holds at most " +
                                         std::to_string(kMaxSurfaces) + " surfaces"};
    Scene s;
    s.name = "formula";
    s.formula = o.formulas.empty() ? std::string() : o.formulas.front();
    for (std::size_t i = 1; i < o.formulas.size(); ++i) {
      SceneSurface more{o.formulas[i], {}, s.shading.front, s.shading.back, 1.0, true};
      more.front.color = kMoreSurfaceColors[(i - 1) % kMoreSurfaceColors.size()];
      s.moreSurfaces.push_back(more);
    }
    s.clip.radius = kDefaultFormulaRadius;
    s.clip.halfExtent = glm::dvec3(kDefaultFormulaRadius);
    return s;
  }
  try {
    return loadGallerySurface(o.target.empty() ? kDefaultSurface : o.target);
  } catch (const SceneError& e) {
    throw UserError{kExitBadInput, e.what()};
  }
}

// --opacity: one value for every surface, or one per surface in scene order.
void applyOpacity(const std::vector<double>& opacities, Scene& s) {
  if (opacities.empty()) return;
  const std::size_t n = static_cast<std::size_t>(s.surfaceCount());
  if (opacities.size() != 1 && opacities.size() != n)
    throw UserError{kExitBadInput, std::to_string(opacities.size()) + " --opacity values for " + std::to_string(n) +
                                       " surfaces: give one for all or one per surface"};
  for (std::size_t i = 0; i < n; ++i) {
    const double v = opacities[opacities.size() == 1 ? 0 : i];
    if (!(v >= 0.0 && v <= 1.0))
      throw UserError{kExitBadInput, "--opacity " + exactDecimal(v) + ": must be in 0..1 (1: opaque)"};
    SceneSurface f = s.surface(static_cast<int>(i));
    f.opacity = v;
    s.setSurface(static_cast<int>(i), f);
  }
}

void applyClip(const std::string& spec, Scene& s) {
  if (spec.empty()) return;
  const std::size_t colon = spec.find(':');
  const std::string shape = spec.substr(0, colon);
  double r = s.clip.boundingRadius();
  if (colon != std::string::npos && (!parseNumber(spec.substr(colon + 1), r) || !(r > 0.0)))
    throw UserError{kExitBadInput, "--clip '" + spec + "': the radius must be a positive number (e.g. sphere:2.5)"};
  if (shape == "sphere") s.clip.shape = ClipShape::Sphere;
  else if (shape == "box") s.clip.shape = ClipShape::Box;
  else if (shape == "none") s.clip.shape = ClipShape::None;
  else throw UserError{kExitBadInput, "--clip '" + spec + "': use sphere:R, box:R or none"};
  s.clip.radius = r;
  s.clip.halfExtent = glm::dvec3(r);
}

} // namespace

void SceneOptions::addTo(CLI::App& cmd) {
  cmd.add_option("surface", target, "Gallery surface name (surfcast list), scene file (.toml) or SURFER file (.jsurf)");
  formulaOption = cmd.add_option("--formula", formulas,
                                 "Formula in x, y, z, e.g. \"x^2+y^2+z^2-1\"; repeat for more surfaces (up to 9)")
                      ->expected(1)
                      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd.add_option("--opacity", opacities, "Surface opacity 0..1: once for all surfaces, or once per surface")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd.add_flag("--lines", lines, "Draw a thin dark line where two surfaces meet");
  layersOption = cmd.add_option("--layers", layers, "Crossings per ray composited for translucent surfaces (1..16)")
                     ->check(CLI::Range(1, kMaxLayers))
                     ->capture_default_str();
  cmd.add_option("--scene", sceneFile, "Scene file (.toml) or SURFER file (.jsurf)");
  cmd.add_option("--param", params, "Parameter value NAME=VALUE (repeatable)");
  cmd.add_option("--size", size, "Image size WxH")->capture_default_str()->each([this](const std::string&) {
    sizeGiven = true;
  });
  cmd.add_option("--eye", eye, "Camera position X,Y,Z");
  cmd.add_option("--target", lookAt, "Point looked at X,Y,Z");
  cmd.add_option("--up", up, "Camera up vector X,Y,Z");
  cmd.add_option("--fov", fov, "Perspective camera, vertical field of view in degrees");
  cmd.add_option("--ortho", ortho, "Orthographic camera with this view height");
  cmd.add_option("--clip", clip, "Clip volume: sphere:R, box:R or none");
  cmd.add_option("--from", from, "Re-render the scene recorded in an image's metadata (size too, unless --size)");
}

Scene SceneOptions::resolve() const {
  Scene s = baseScene(*this);
  for (const std::string& p : params) {
    const std::size_t eq = p.find('=');
    double v = 0.0;
    if (eq == std::string::npos || eq == 0 || !parseNumber(p.substr(eq + 1), v))
      throw UserError{kExitBadInput, "--param '" + p + "': expected NAME=VALUE with a finite number, e.g. a=0.5"};
    checkParameterName(s, p.substr(0, eq), "--param '" + p + "'");
    s.setParameter(p.substr(0, eq), v);
  }
  applyOpacity(opacities, s);
  if (lines) s.intersectionLines = true;
  const bool hadCamera = s.camera.has_value();
  applyClip(clip, s);
  if (fov && ortho) throw UserError{kExitBadInput, "--fov and --ortho exclude each other: choose one projection"};
  if (fov && !(*fov > 0.0 && *fov < 180.0)) throw UserError{kExitBadInput, "--fov must be between 0 and 180 degrees"};
  if (ortho && !(*ortho > 0.0)) throw UserError{kExitBadInput, "--ortho needs a positive view height"};
  Camera cam = s.effectiveCamera();
  if (!hadCamera || !clip.empty()) {
    // No explicit camera: frame the (possibly new) clip volume in the chosen projection.
    cam = defaultCamera(s.clip, ortho ? Projection::Orthographic : cam.projection, fov.value_or(cam.fovYDegrees));
    if (hadCamera) cam.up = s.camera->up;
  }
  if (fov) {
    cam.projection = Projection::Perspective;
    cam.fovYDegrees = *fov;
  }
  if (ortho) {
    cam.projection = Projection::Orthographic;
    cam.orthoHeight = *ortho;
  }
  if (!eye.empty()) cam.eye = parseVector(eye, "--eye");
  if (!lookAt.empty()) cam.target = parseVector(lookAt, "--target");
  if (!up.empty()) cam.up = parseVector(up, "--up");
  s.camera = cam;
  return s;
}

const io::Metadata& SceneOptions::recordedMetadata() const {
  if (!m_recorded) m_recorded = io::readMetadata(from);
  return *m_recorded;
}

int SceneOptions::recordedSetting(const std::string& key, int lo, int hi, int fallback) const {
  if (from.empty()) return fallback;
  const std::string text = metadataValue(recordedMetadata(), key);
  if (text.empty()) return fallback; // an older image, or one another tool wrote
  double v = 0;
  if (!(parseNumber(text, v) && v >= lo && v <= hi && v == std::floor(v)))
    throw UserError{kExitBadInput, from + ": its " + key + " '" + text + "' is not a whole number in " +
                                       std::to_string(lo) + ".." + std::to_string(hi) +
                                       ": give the setting on the command line, or re-render the image"};
  return static_cast<int>(v);
}

int SceneOptions::recordedAntialiasing(int fallback) const { return recordedSetting("surfcast:aa", 1, 8, fallback); }

void SceneOptions::applyRecordedLayers() {
  if (!layersOption || layersOption->count() == 0) layers = recordedSetting("surfcast:layers", 1, kMaxLayers, layers);
}

void SceneOptions::imageSize(int& width, int& height) const {
  std::string spec = size;
  if (!from.empty() && !sizeGiven) {
    const std::string recorded = metadataValue(recordedMetadata(), "surfcast:size");
    if (!recorded.empty()) spec = recorded;
  }
  const std::size_t x = spec.find_first_of("xX");
  double w = 0, h = 0;
  if (x == std::string::npos || !parseNumber(spec.substr(0, x), w) || !parseNumber(spec.substr(x + 1), h) ||
      w != std::floor(w) || h != std::floor(h))
    throw UserError{kExitBadInput, "--size '" + spec + "': expected WIDTHxHEIGHT in pixels, e.g. 512x512"};
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide || w * h > static_cast<double>(kMaxImagePixels))
    throw UserError{kExitBadInput, "--size '" + spec + "': each side must be 1.." + std::to_string(kMaxImageSide) +
                                       " and at most " + std::to_string(kMaxImagePixels) + " pixels in all"};
  width = static_cast<int>(w);
  height = static_cast<int>(h);
}

namespace {
std::string vec(const glm::dvec3& v) { return exactDecimal(v.x) + "," + exactDecimal(v.y) + "," + exactDecimal(v.z); }
} // namespace

void checkParameterName(const Scene& scene, const std::string& name, const std::string& what) {
  const std::vector<std::string> names = scene.parameterNames();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw UserError{kExitBadInput, what + ": '" + scene.name + "' has no parameter " + name +
                                     (known.empty() ? std::string(" (it has none)") : "; its parameters: " + known)};
}

std::string plainFileName(const std::string& name) {
  std::string out = name.empty() ? std::string("surface") : name;
  for (char& c : out)
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
  if (out[0] == '.') out[0] = '_';
  if (out.size() > 200) out.resize(200); // with ".png", within a file name's 255 bytes
  return out;
}

std::string describeParameters(const Scene& scene) {
  std::string out;
  for (const ParameterRange& p : scene.parameters)
    out += (out.empty() ? "" : ";") + p.name + "=" + exactDecimal(p.value);
  return out;
}

std::string describeCamera(const Camera& c) {
  std::string out = c.projection == Projection::Perspective ? "perspective;fov=" + exactDecimal(c.fovYDegrees)
                                                            : "orthographic;height=" + exactDecimal(c.orthoHeight);
  return out + ";eye=" + vec(c.eye) + ";target=" + vec(c.target) + ";up=" + vec(c.up);
}

std::string describeClip(const ClipVolume& clip) {
  switch (clip.shape) {
  case ClipShape::Sphere: return "sphere;center=" + vec(clip.center) + ";radius=" + exactDecimal(clip.radius);
  case ClipShape::Box: return "box;center=" + vec(clip.center) + ";half_extent=" + vec(clip.halfExtent);
  case ClipShape::None: return "none;bounding_radius=" + exactDecimal(clip.radius);
  }
  return "";
}

namespace {

// The first bytes of a file (empty where it cannot be read).
std::string fileStart(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  return head;
}

// The last picture a surf script draws, as a scene (core/surf_script.h).
Scene surfScriptScene(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::ios_base::failure("unreadable");
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<SurfImage> images;
  try {
    images = runSurfScript(text.str(), file, "unsaved.png");
  } catch (const SurfScriptError& e) {
    throw UserError{kExitBadInput, e.headline() + " (a surf script: docs/usage.md)" + e.caret()};
  }
  for (auto it = images.rbegin(); it != images.rend(); ++it)
    if (it->curveFormula.empty()) return it->scene;
  throw UserError{kExitBadInput, file + ": the surf script draws no surface (draw_surface)"};
}

} // namespace

SceneFileKind sceneFileKind(const std::string& file) {
  if (file.ends_with(".jsurf")) return SceneFileKind::Jsurf;
  if (file.ends_with(".toml")) return SceneFileKind::Toml;
  if (file.ends_with(".pic")) return SceneFileKind::SurfScript;
  // By content (Singular's surfer() writes a .jsurf without an extension): jsurf's properties,
  // surf's statements, else TOML.
  const std::string head = fileStart(file);
  if (head.starts_with("#jSurfer") || head.find("surface_equation=") != std::string::npos) return SceneFileKind::Jsurf;
  if (head.find("draw_surface") != std::string::npos || head.find("surface=") != std::string::npos ||
      head.find("surface =") != std::string::npos)
    return head.find("formula") != std::string::npos ? SceneFileKind::Toml : SceneFileKind::SurfScript;
  return SceneFileKind::Toml;
}

bool isSceneFile(const std::string& target) {
  if (target.ends_with(".toml") || target.ends_with(".jsurf") || target.ends_with(".pic")) return true;
  std::error_code ec;
  return !target.empty() && std::filesystem::is_regular_file(target, ec);
}

Scene loadSceneFile(const std::string& file, std::vector<std::string>& unsupported) {
  try {
    switch (sceneFileKind(file)) {
    case SceneFileKind::Jsurf: return loadJsurf(file, unsupported);
    case SceneFileKind::SurfScript: return surfScriptScene(file);
    case SceneFileKind::Toml: break;
    }
    return loadScene(file);
  } catch (const SceneError& e) {
    throw UserError{kExitBadInput, e.what()};
  } catch (const std::ios_base::failure&) {
    // The stream's own text ("iostream error") says nothing useful: say what is wrong.
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
      throw UserError{kExitIo, "scene file " + file + " does not exist: check the path"};
    throw UserError{kExitIo, "cannot read scene file " + file + ": check its permissions"};
  }
}

io::Metadata renderMetadata(const Scene& scene, int degree, int width, int height, int aa, const std::string& renderer,
                            int layers) {
  return {
      {"surfcast:scene", sceneToToml(scene)},
      {"surfcast:size", std::to_string(width) + "x" + std::to_string(height)},
      {"surfcast:aa", std::to_string(aa)},
      {"surfcast:layers", std::to_string(layers)},
      {"ImageDescription", scene.title.empty() ? scene.formula : scene.title + ": " + scene.formula},
      {"surfcast:name", scene.name},
      {"surfcast:formula", scene.formula},
      {"surfcast:parameters", describeParameters(scene)},
      {"surfcast:degree", std::to_string(degree)},
      {"surfcast:camera", describeCamera(scene.effectiveCamera())},
      {"surfcast:clip", describeClip(scene.clip)},
      {"surfcast:renderer", renderer},
  };
}

} // namespace sc::app
