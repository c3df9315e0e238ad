#include "core/jsurf.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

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
      const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
      if (r.ec != std::errc() || r.ptr != word.data() + word.size() || !std::isfinite(v))
        throw SceneError(m_file, p.line, key + ": '" + word + "' is not a number");
      out.push_back(v);
    }
    if (out.size() != count)
      throw SceneError(m_file, p.line, key + " needs " + std::to_string(count) + " number" + (count > 1 ? "s" : "") +
                                           ", found " + std::to_string(out.size()));
    return out;
  }

  double number(const std::string& key) { return numbers(key, 1)[0]; }
  glm::dvec3 vec3(const std::string& key) {
    const auto v = numbers(key, 3);
    return {v[0], v[1], v[2]};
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

void readMaterial(Reader& r, const std::string& side, Material& m) {
  const std::string p = side + "_material_";
  if (r.has(p + "color")) m.color = r.vec3(p + "color");
  if (r.has(p + "ambient_intensity")) m.ambient = r.number(p + "ambient_intensity");
  if (r.has(p + "diffuse_intensity")) m.diffuse = r.number(p + "diffuse_intensity");
  for (const char* spelling : {"specular_intensity", "specular_iIntensity"})
    if (r.has(p + spelling)) m.specular = r.number(p + spelling);
  if (r.has(p + "shininess")) m.shininess = r.number(p + "shininess");
}

void readLights(Reader& r, Scene& s) {
  std::vector<Light> lights;
  for (int i = 0; i < 8; ++i) {
    const std::string n = std::to_string(i);
    if (!r.has("light_position_" + n)) continue;
    const glm::dvec3 position = r.vec3("light_position_" + n);
    const glm::dvec3 color = r.has("light_color_" + n) ? r.vec3("light_color_" + n) : glm::dvec3(1.0);
    const double intensity = r.has("light_intensity_" + n) ? r.number("light_intensity_" + n) : 1.0;
    const bool on = !r.has("light_status_" + n) || r.text("light_status_" + n) == "ON";
    if (on && glm::length(position) > 0.0) lights.push_back({position, intensity * color});
  }
  if (!lights.empty()) s.shading.lights = lights;
}

// SURFER rotates the surface by M; Surfcast keeps the surface and turns the camera by M^-1 = M^T.
void readCamera(Reader& r, Scene& s) {
  glm::dmat3 rotation(1.0);
  if (r.has("rotation_matrix")) {
    const auto m = r.numbers("rotation_matrix", 16);
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) rotation[col][row] = m[static_cast<std::size_t>(row * 4 + col)];
  }
  const glm::dmat3 inverse = glm::transpose(rotation);
  const double radius = s.clip.radius;
  Camera cam;
  const std::string type = r.has("camera_type") ? r.text("camera_type") : "ORTHOGRAPHIC_CAMERA";
  if (type == "ORTHOGRAPHIC_CAMERA") {
    cam.projection = Projection::Orthographic;
    cam.orthoHeight = (r.has("camera_height") ? r.number("camera_height") : 2.0) * radius;
  } else if (type == "PERSPECTIVE_CAMERA") {
    cam = defaultCamera(s.clip, Projection::Perspective, r.has("camera_fov_y") ? r.number("camera_fov_y") : 60.0);
    if (r.has("camera_height")) r.use("camera_height");
  } else {
    throw SceneError(r.file(), r.line("camera_type"), "camera_type '" + type + "': expected ORTHOGRAPHIC_CAMERA or PERSPECTIVE_CAMERA");
  }
  const double distance = cam.projection == Projection::Perspective ? glm::length(cam.eye - cam.target) : 3.0 * radius;
  cam.target = glm::dvec3(0.0);
  cam.eye = distance * (inverse * glm::dvec3(0.0, 0.0, 1.0));
  cam.up = inverse * glm::dvec3(0.0, 1.0, 0.0);
  s.camera = cam;
}

} // namespace

Scene parseJsurf(const std::string& text, const std::string& fileName, std::vector<std::string>& unsupported) {
  const auto props = parseProperties(text);
  Reader r(props, fileName);
  if (!r.has("surface_equation")) throw SceneError(fileName, 1, "no surface_equation: not a jsurf surface description");
  Scene s;
  s.formula = r.text("surface_equation");
  for (const auto& [key, p] : props)
    if (key.rfind("surface_parameter_", 0) == 0) {
      const std::string name = key.substr(std::string("surface_parameter_").size());
      s.setParameter(name, r.number(key));
    }
  const double scaleFactor = r.has("scale_factor") ? r.number("scale_factor") : 0.0;
  if (!(std::fabs(scaleFactor) < 300)) throw SceneError(fileName, r.line("scale_factor"), "scale_factor out of range");
  s.clip.radius = std::pow(10.0, scaleFactor);
  s.clip.halfExtent = glm::dvec3(s.clip.radius);
  readCamera(r, s);
  readMaterial(r, "front", s.shading.front);
  readMaterial(r, "back", s.shading.back);
  readLights(r, s);
  if (r.has("background_color")) s.shading.background = glm::dvec4(r.vec3("background_color"), 1.0);
  unsupported = r.unused();
  return s;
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
