#include "core/jsurf.h"

#include "core/number_text.h"
#include "core/portable.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sc {
namespace {

struct Property {
  std::string value;
  int line = 0;
};

// Java properties: `key=value`, `key: value` or `key value`; # and ! start comments; a
// trailing backslash continues the line; \t \n \r \f \uXXXX (ASCII only) and \<char> escapes.
std::map<std::string, Property> parseProperties(const std::string& text) {
  std::map<std::string, Property> props;
  std::istringstream in(text);
  std::string raw, logical;
  int line = 0, start = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    std::size_t first = raw.find_first_not_of(" \t\f");
    if (logical.empty()) {
      if (first == std::string::npos || raw[first] == '#' || raw[first] == '!') continue;
      start = line;
      raw = raw.substr(first);
    } else {
      raw = first == std::string::npos ? "" : raw.substr(first);
    }
    std::size_t backslashes = 0;
    while (backslashes < raw.size() && raw[raw.size() - 1 - backslashes] == '\\') ++backslashes;
    if (backslashes % 2 == 1) {
      logical += raw.substr(0, raw.size() - 1);
      continue;
    }
    logical += raw;
    // Split at the first unescaped = : or whitespace.
    std::string key, value;
    std::size_t i = 0;
    for (; i < logical.size(); ++i) {
      const char c = logical[i];
      if (c == '\\' && i + 1 < logical.size()) {
        key += logical[++i];
        continue;
      }
      if (c == '=' || c == ':' || c == ' ' || c == '\t') break;
      key += c;
    }
    while (i < logical.size() && (logical[i] == ' ' || logical[i] == '\t')) ++i;
    if (i < logical.size() && (logical[i] == '=' || logical[i] == ':')) ++i;
    while (i < logical.size() && (logical[i] == ' ' || logical[i] == '\t')) ++i;
    for (; i < logical.size(); ++i) {
      char c = logical[i];
      if (c == '\\' && i + 1 < logical.size()) {
        c = logical[++i];
        if (c == 't') c = '\t';
        else if (c == 'n') c = '\n';
        else if (c == 'r') c = '\r';
        else if (c == 'f') c = '\f';
        else if (c == 'u' && i + 4 < logical.size()) {
          unsigned code = 0;
          std::from_chars(logical.data() + i + 1, logical.data() + i + 5, code, 16);
          c = code < 128 ? static_cast<char>(code) : '?';
          i += 4;
        }
      }
      value += c;
    }
    props[key] = {value, start};
    logical.clear();
  }
  return props;
}

class Reader {
public:
  Reader(const std::map<std::string, Property>& props, std::string file) : m_props(props), m_file(std::move(file)) {}

  bool has(const std::string& key) const { return m_props.count(key) > 0; }
  void use(const std::string& key) { m_used.insert(key); }

  std::vector<double> numbers(const std::string& key, std::size_t count) {
    use(key);
    const Property& p = m_props.at(key);
    std::vector<double> out;
    std::istringstream in(p.value);
    std::string word;
    while (in >> word) {
      double v = 0;
      const auto r = parseDouble(word.data(), word.data() + word.size(), v);
      if (r.ec != std::errc() || r.ptr != word.data() + word.size() || !std::isfinite(v))
        throw SceneError(m_file, p.line, key + ": '" + word + "' is not a number");
      out.push_back(v);
    }
    if (out.size() != count)
      throw SceneError(m_file, p.line,
                       key + " needs " + std::to_string(count) + " number" + (count > 1 ? "s" : "") + ", found " +
                           std::to_string(out.size()));
    return out;
  }

  double number(const std::string& key) { return numbers(key, 1)[0]; }
  glm::dvec3 vec3(const std::string& key) {
    const auto v = numbers(key, 3);
    return {v[0], v[1], v[2]};
  }
  // A shading value, which must lie in [lo, hi] (SURFER's sliders give nothing outside): a value
  // outside is refused, not drawn as an unlit or negative colour.
  double number(const std::string& key, double lo, double hi) {
    const double v = number(key);
    if (!(v >= lo && v <= hi)) failRange(key, lo, hi);
    return v;
  }
  glm::dvec3 colour(const std::string& key) {
    const glm::dvec3 c = vec3(key);
    for (int i = 0; i < 3; ++i)
      if (!(c[i] >= 0.0 && c[i] <= 1.0)) failRange(key, 0.0, 1.0);
    return c;
  }
  [[noreturn]] void failRange(const std::string& key, double lo, double hi) const {
    const Property& p = m_props.at(key);
    throw SceneError(m_file, p.line,
                     key + " '" + p.value + "' is out of range: " +
                         (std::isinf(hi) ? "each value must be at least " + exactDecimal(lo)
                                         : "each value must be in " + exactDecimal(lo) + ".." + exactDecimal(hi)));
  }
  std::string text(const std::string& key) {
    use(key);
    return m_props.at(key).value;
  }
  int line(const std::string& key) const { return m_props.at(key).line; }

  std::vector<std::string> unused() const {
    std::vector<std::string> out;
    for (const auto& [k, p] : m_props)
      if (!m_used.count(k)) out.push_back(k);
    return out;
  }

  const std::string& file() const { return m_file; }

private:
  const std::map<std::string, Property>& m_props;
  std::string m_file;
  std::set<std::string> m_used;
};

// The upper end of an intensity's range: none.
constexpr double kAny = std::numeric_limits<double>::infinity();

void readMaterial(Reader& r, const std::string& side, Material& m) {
  const std::string p = side + "_material_";
  if (r.has(p + "color")) m.color = r.colour(p + "color");
  if (r.has(p + "ambient_intensity")) m.ambient = r.number(p + "ambient_intensity", 0.0, kAny);
  if (r.has(p + "diffuse_intensity")) m.diffuse = r.number(p + "diffuse_intensity", 0.0, kAny);
  for (const char* spelling : {"specular_intensity", "specular_iIntensity"})
    if (r.has(p + spelling)) m.specular = r.number(p + spelling, 0.0, kAny);
  if (r.has(p + "shininess")) m.shininess = r.number(p + "shininess", 0.0, kAny);
}

void readLights(Reader& r, Scene& s) {
  std::vector<Light> lights;
  for (int i = 0; i < 8; ++i) {
    const std::string n = std::to_string(i);
    if (!r.has("light_position_" + n)) continue;
    const glm::dvec3 position = r.vec3("light_position_" + n);
    const glm::dvec3 color = r.has("light_color_" + n) ? r.colour("light_color_" + n) : glm::dvec3(1.0);
    const double intensity = r.has("light_intensity_" + n) ? r.number("light_intensity_" + n, 0.0, kAny) : 1.0;
    const std::string status = r.has("light_status_" + n) ? r.text("light_status_" + n) : "ON";
    if (status != "ON" && status != "OFF")
      throw SceneError(r.file(), r.line("light_status_" + n),
                       "light_status_" + n + " '" + status + "': expected ON or OFF");
    const bool on = status == "ON";
    if (on && glm::length(position) > 0.0) lights.push_back({position, intensity * color});
  }
  if (!lights.empty()) s.shading.lights = lights;
}

// A 4x4 matrix key: 16 numbers, row-major, as jsurf writes them (BasicIO); applied to column
// vectors (javax.vecmath's transform), so glm's m[col][row] = number (row, col).
glm::dmat4 readMatrix(Reader& r, const std::string& key) {
  glm::dmat4 m(1.0);
  if (!r.has(key)) return m;
  const auto v = r.numbers(key, 16);
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) m[col][row] = v[static_cast<std::size_t>(row * 4 + col)];
  return m;
}

// Whether m's linear part is a rotation times a uniform scale (returned in scale), so that it
// maps spheres to spheres.
bool isSimilarity(const glm::dmat4& m, double& scale) {
  const glm::dvec3 c0(m[0]), c1(m[1]), c2(m[2]);
  scale = glm::length(c0);
  const double tol = 1e-9 * std::max(scale, 1e-300);
  return scale > 0.0 && std::fabs(glm::length(c1) - scale) <= tol && std::fabs(glm::length(c2) - scale) <= tol &&
         std::fabs(glm::dot(c0, c1)) <= tol * scale && std::fabs(glm::dot(c0, c2)) <= tol * scale &&
         std::fabs(glm::dot(c1, c2)) <= tol * scale && m[0][3] == 0.0 && m[1][3] == 0.0 && m[2][3] == 0.0 &&
         m[3][3] == 1.0;
}

// jsurf's view (FileFormat.load, RayCreator): a camera-space point p (eye at the origin, looking
// down -z, y up) is at T C^-1 p in clipping space, where the clip sphere is the unit ball, and at
// S T C^-1 p in surface space, where f is evaluated: T = transform_matrix · rotation_matrix,
// C = camera_transform, S = surface_transform_matrix · 10^scale_factor. Surfcast's world is
// jsurf's surface space, so the camera is W = S T C^-1 applied to the camera-space eye, view
// direction and up vector, and the clip sphere is S's image of the unit ball.
void readView(Reader& r, Scene& s) {
  const double scaleFactor = r.has("scale_factor") ? r.number("scale_factor") : 0.0;
  if (!(std::fabs(scaleFactor) < 300)) throw SceneError(r.file(), r.line("scale_factor"), "scale_factor out of range");
  const glm::dmat4 surface =
      readMatrix(r, "surface_transform_matrix") * glm::dmat4(glm::dmat3(std::pow(10.0, scaleFactor)));
  double radius = 0.0;
  if (!isSimilarity(surface, radius))
    throw SceneError(r.file(), r.has("surface_transform_matrix") ? r.line("surface_transform_matrix") : 1,
                     "surface_transform_matrix must be a rotation, uniform scale and translation: Surfcast's clip "
                     "sphere cannot become an ellipsoid");
  // A singular T collapses the view (its eye, direction or up would be 0): say which key.
  glm::dmat4 transform(1.0);
  for (const char* key : {"transform_matrix", "rotation_matrix"}) {
    const glm::dmat4 m = readMatrix(r, key);
    if (!(std::fabs(glm::determinant(glm::dmat3(m))) > 1e-12))
      throw SceneError(r.file(), r.line(key),
                       std::string(key) + " is singular (its 3x3 part has determinant 0): SURFER writes a rotation "
                                          "here; fix or remove the key");
    transform = transform * m;
  }
  const glm::dmat4 camera = readMatrix(r, "camera_transform");
  if (std::fabs(glm::determinant(camera)) < 1e-300)
    throw SceneError(r.file(), r.line("camera_transform"), "camera_transform is not invertible");
  const glm::dmat4 world = surface * transform * glm::inverse(camera);
  s.clip.shape = ClipShape::Sphere;
  s.clip.center = glm::dvec3(surface[3]);
  s.clip.radius = radius;
  s.clip.halfExtent = glm::dvec3(radius);

  const glm::dvec3 eye(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
  const glm::dvec3 forward = glm::normalize(glm::dvec3(world * glm::dvec4(0.0, 0.0, -1.0, 0.0)));
  const glm::dvec3 up(world * glm::dvec4(0.0, 1.0, 0.0, 0.0));
  Camera cam;
  cam.up = glm::normalize(up);
  // jsurf's pixel grid (pixel x at x / (W - 1) of the view), but where Surfcast wrote the file
  // from a scene on its own (surfcast_pixel_grid, a key SURFER ignores), so that its exports
  // come back as they were.
  cam.pixelGrid = PixelGrid::Corners;
  if (r.has("surfcast_pixel_grid")) {
    const std::string grid = r.text("surfcast_pixel_grid");
    if (!parsePixelGrid(grid, cam.pixelGrid))
      throw SceneError(r.file(), r.line("surfcast_pixel_grid"),
                       "surfcast_pixel_grid '" + grid + "': expected centers or corners");
  }
  // Surfcast's own exports keep a perspective camera in surfcast_camera_* (sceneToJsurf).
  const bool ours = r.has("surfcast_camera_type");
  const std::string typeKey = ours ? "surfcast_camera_type" : "camera_type";
  const std::string fovKey = ours ? "surfcast_camera_fov_y" : "camera_fov_y";
  if (ours && r.has("camera_type")) r.use("camera_type");
  const std::string type = r.has(typeKey) ? r.text(typeKey) : "ORTHOGRAPHIC_CAMERA";
  // The point of the view line nearest the clip centre: the target, and the orbit's pivot.
  const double along = glm::dot(s.clip.center - eye, forward);
  if (type == "ORTHOGRAPHIC_CAMERA") {
    cam.projection = Projection::Orthographic;
    // jsurf's orthographic rays are whole lines through the clip sphere; Surfcast's start at
    // the eye, so the eye steps back along the view line to outside the sphere.
    cam.target = eye + along * forward;
    cam.eye = cam.target - 3.0 * radius * forward;
    cam.orthoHeight = (r.has("camera_height") ? r.number("camera_height") : 2.0) * glm::length(up);
    if (r.has(fovKey)) r.use(fovKey);
  } else if (type == "PERSPECTIVE_CAMERA") {
    cam.projection = Projection::Perspective;
    cam.fovYDegrees = r.has(fovKey) ? r.number(fovKey) : 60.0;
    if (!(cam.fovYDegrees > 0.0 && cam.fovYDegrees < 180.0))
      throw SceneError(r.file(), r.line(fovKey), fovKey + " must be between 0 and 180 degrees");
    cam.eye = eye;
    cam.target = eye + std::max(along, 1e-3 * radius) * forward;
    if (r.has("camera_height")) r.use("camera_height");
  } else {
    throw SceneError(r.file(), r.line(typeKey),
                     typeKey + " '" + type + "': expected ORTHOGRAPHIC_CAMERA or PERSPECTIVE_CAMERA");
  }
  s.camera = cam;
}

} // namespace

Scene parseJsurf(const std::string& text, const std::string& fileName, std::vector<std::string>& unsupported) {
  const auto props = parseProperties(text);
  Reader r(props, fileName);
  if (!r.has("surface_equation")) throw SceneError(fileName, 1, "no surface_equation: not a jsurf surface description");
  Scene s;
  s.formula = r.text("surface_equation");
  s.formulaOrigins = {fileName + ":" + std::to_string(r.line("surface_equation"))};
  for (const auto& [key, p] : props)
    if (key.rfind("surface_parameter_", 0) == 0) {
      const std::string name = key.substr(std::string("surface_parameter_").size());
      s.setParameter(name, r.number(key));
    }
  readView(r, s);
  readMaterial(r, "front", s.shading.front);
  readMaterial(r, "back", s.shading.back);
  readLights(r, s);
  if (r.has("background_color")) s.shading.background = glm::dvec4(r.colour("background_color"), 1.0);
  unsupported = r.unused();
  // SURFER opens a file whose parameters its formula does not use (Singular's surfer() writes
  // surface_parameter_a whatever the formula), so Surfcast does too: they are dropped and named
  // with the ignored keys. (A TOML scene refuses them: checkDeclaredParameters.)
  const std::vector<std::string> used = s.formulaParameterNames();
  std::erase_if(s.parameters, [&](const ParameterRange& p) {
    if (std::binary_search(used.begin(), used.end(), p.name)) return false;
    unsupported.push_back("surface_parameter_" + p.name + " (not in the formula)");
    return true;
  });
  return s;
}

namespace {

// The formula without its /* comments */, which jsurf's parser does not take.
std::string withoutComments(const std::string& formula) {
  std::string out;
  for (std::size_t i = 0; i < formula.size(); ++i) {
    if (formula.compare(i, 2, "/*") == 0) {
      const std::size_t end = formula.find("*/", i + 2);
      if (end == std::string::npos) break;
      i = end + 1;
      out += ' ';
      continue;
    }
    out += formula[i];
  }
  const std::size_t first = out.find_first_not_of(' '), last = out.find_last_not_of(' ');
  return first == std::string::npos ? std::string() : out.substr(first, last - first + 1);
}

std::string vec3Text(const glm::dvec3& v) {
  return exactDecimal(v.x) + " " + exactDecimal(v.y) + " " + exactDecimal(v.z);
}

// Row-major, as readMatrix reads it.
std::string matrixText(const glm::dmat4& m) {
  std::string out;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) out += (out.empty() ? "" : " ") + exactDecimal(m[col][row]);
  return out;
}

void writeMaterial(std::ostringstream& out, const std::string& side, const Material& m) {
  out << side << "_material_color=" << vec3Text(m.color) << "\n"
      << side << "_material_ambient_intensity=" << exactDecimal(m.ambient) << "\n"
      << side << "_material_diffuse_intensity=" << exactDecimal(m.diffuse) << "\n"
      << side << "_material_specular_intensity=" << exactDecimal(m.specular) << "\n"
      << side << "_material_shininess=" << exactDecimal(m.shininess) << "\n";
}

} // namespace

std::string sceneToJsurf(const Scene& scene) {
  if (scene.clip.shape != ClipShape::Sphere)
    throw std::invalid_argument("a .jsurf holds a clip sphere only: give the scene a clip sphere (clip = sphere:R)");
  const Camera cam = scene.effectiveCamera();
  const double radius = scene.clip.radius;
  // The inverse of readView: S = translate(centre) · radius (scale_factor = log10 radius),
  // T = rotation_matrix with the camera's right, up and backward axes as columns, and
  // C = camera_transform moving the eye to the origin, so that S T C^-1 is the camera.
  const glm::dvec3 back = glm::normalize(cam.eye - cam.target);
  const glm::dvec3 right = glm::normalize(glm::cross(cam.up, back));
  const glm::dvec3 up = glm::cross(back, right);
  glm::dmat4 rotation(1.0);
  rotation[0] = glm::dvec4(right, 0.0);
  rotation[1] = glm::dvec4(up, 0.0);
  rotation[2] = glm::dvec4(back, 0.0);
  const glm::dvec3 eyeInClip = glm::transpose(glm::dmat3(rotation)) * ((cam.eye - scene.clip.center) / radius);
  glm::dmat4 camera(1.0);
  camera[3] = glm::dvec4(-eyeInClip, 1.0);
  glm::dmat4 surface(1.0);
  surface[3] = glm::dvec4(scene.clip.center, 1.0);

  std::ostringstream out;
  out << "# Written by Surfcast" << (scene.name.empty() ? std::string() : " from " + scene.name) << "\n"
      << "surface_equation=" << withoutComments(scene.formula) << "\n";
  for (const ParameterRange& p : scene.parameters)
    out << "surface_parameter_" << p.name << "=" << exactDecimal(p.value) << "\n";
  out << "scale_factor=" << exactDecimal(std::log10(radius)) << "\n";
  if (scene.clip.center != glm::dvec3(0.0)) out << "surface_transform_matrix=" << matrixText(surface) << "\n";
  out << "rotation_matrix=" << matrixText(rotation) << "\n"
      << "camera_transform=" << matrixText(camera) << "\n";
  // SURFER has only orthographic views, and jsurf's perspective camera draws nothing once the
  // eye is outside its clip sphere (measured with jsurf-alggeo 0.4.1: a sphere filling the
  // view from 1.5 to 4 radii out, 0 pixels). So a perspective camera goes to them as the
  // orthographic view of the same direction and framing (the height the perspective view has
  // at the target), and to Surfcast as itself, in keys SURFER ignores.
  double height = cam.orthoHeight;
  if (cam.projection == Projection::Perspective) {
    height = 2.0 * glm::length(cam.eye - cam.target) * std::tan(0.5 * cam.fovYDegrees * std::numbers::pi / 180.0);
    out << "surfcast_camera_type=PERSPECTIVE_CAMERA\nsurfcast_camera_fov_y=" << exactDecimal(cam.fovYDegrees) << "\n";
  }
  out << "camera_type=ORTHOGRAPHIC_CAMERA\ncamera_height=" << exactDecimal(height / radius) << "\n";
  // SURFER samples the view on its own grid (pixel corners: PixelGrid), half a pixel from
  // Surfcast's at the border; Surfcast keeps the scene's.
  if (cam.pixelGrid != PixelGrid::Corners) out << "surfcast_pixel_grid=" << pixelGridName(cam.pixelGrid) << "\n";
  writeMaterial(out, "front", scene.shading.front);
  writeMaterial(out, "back", scene.shading.back);
  // Surfcast's lights are directions in camera space; jsurf's are points there, so each goes
  // far out along its direction (1000 clip radii: within 1e-3 rad of parallel over the ball).
  // Colours above 1 become an intensity.
  for (std::size_t i = 0; i < scene.shading.lights.size() && i < static_cast<std::size_t>(kMaxLights); ++i) {
    const Light& l = scene.shading.lights[i];
    const double intensity = std::max({1.0, l.color.r, l.color.g, l.color.b});
    out << "light_status_" << i << "=ON\n"
        << "light_position_" << i << "=" << vec3Text(1000.0 * glm::normalize(l.direction)) << "\n"
        << "light_color_" << i << "=" << vec3Text(l.color / intensity) << "\n"
        << "light_intensity_" << i << "=" << exactDecimal(intensity) << "\n";
  }
  out << "background_color=" << vec3Text(glm::dvec3(scene.shading.background)) << "\n";
  return out.str();
}

Scene loadJsurf(const std::string& path, std::vector<std::string>& unsupported) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::ios_base::failure("cannot read jsurf file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  Scene s = parseJsurf(text.str(), path, unsupported);
  const std::size_t slash = path.find_last_of('/');
  const std::string base = path.substr(slash == std::string::npos ? 0 : slash + 1);
  s.name = base.substr(0, base.rfind('.'));
  return s;
}

} // namespace sc
