#include "core/scene.h"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>

namespace sc {

namespace {

expr::ParameterMap valuesOf(const std::vector<ParameterRange>& parameters) {
  expr::ParameterMap m;
  for (const ParameterRange& p : parameters) m[p.name] = p.value;
  return m;
}

} // namespace

expr::ParameterMap SceneSurface::parameterValues() const { return valuesOf(parameters); }

SceneSurface Scene::surface(int i) const {
  if (i > 0) return moreSurfaces.at(static_cast<std::size_t>(i - 1));
  return SceneSurface{formula, parameters, shading.front, shading.back, opacity, visible};
}

void Scene::setSurface(int i, const SceneSurface& s) {
  if (i > 0) {
    moreSurfaces.at(static_cast<std::size_t>(i - 1)) = s;
    return;
  }
  formula = s.formula;
  parameters = s.parameters;
  shading.front = s.front;
  shading.back = s.back;
  opacity = s.opacity;
  visible = s.visible;
}

void Scene::removeSurface(int i) {
  if (moreSurfaces.empty() || i < 0 || i >= surfaceCount()) return;
  if (i == 0) setSurface(0, moreSurfaces.front());
  moreSurfaces.erase(moreSurfaces.begin() + (i == 0 ? 0 : i - 1));
  if (i < static_cast<int>(formulaOrigins.size())) formulaOrigins.erase(formulaOrigins.begin() + i);
}

expr::ParameterMap Scene::parameterValues() const { return valuesOf(parameters); }

namespace {

void setIn(std::vector<ParameterRange>& parameters, const std::string& parameter, double value) {
  for (ParameterRange& p : parameters)
    if (p.name == parameter) {
      p.value = value;
      return;
    }
  parameters.push_back({parameter, value, std::min(0.0, value), std::max(1.0, value)});
}

} // namespace

void Scene::setParameter(const std::string& parameter, double value) {
  setIn(parameters, parameter, value);
  for (SceneSurface& s : moreSurfaces) setIn(s.parameters, parameter, value);
}

namespace {

class Reader {
public:
  explicit Reader(std::string file) : m_file(std::move(file)) {}

  int line(const toml::node& n) const { return static_cast<int>(n.source().begin.line); }
  std::string where(const toml::node& n) const { return m_file + ":" + std::to_string(line(n)); }
  [[noreturn]] void fail(const toml::node& n, const std::string& what) const {
    throw SceneError(m_file, line(n), what);
  }

  void allowOnly(const toml::table& t, std::initializer_list<std::string_view> keys, const std::string& where) const {
    for (auto&& [key, node] : t) {
      bool known = false;
      for (std::string_view k : keys) known = known || key.str() == k;
      if (known) continue;
      std::string list;
      for (std::string_view k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      fail(node, "unknown key '" + std::string(key.str()) + "' in " + where + " (allowed: " + list + ")");
    }
  }

  const toml::table& table(const toml::node& n, const std::string& what) const {
    if (!n.is_table()) fail(n, what + " must be a table");
    return *n.as_table();
  }

  std::string string(const toml::node& n, const std::string& what) const {
    if (!n.is_string()) fail(n, what + " must be a string");
    return n.as_string()->get();
  }

  double number(const toml::node& n, const std::string& what) const {
    if (!n.is_number()) fail(n, what + " must be a number");
    const double v = n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
    if (!std::isfinite(v)) fail(n, what + " must be finite");
    return v;
  }

  glm::dvec3 vec3(const toml::node& n, const std::string& what) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) fail(n, what + " must be an array of 3 numbers, e.g. [0, 0, 1]");
    return {number(*a->get(0), what), number(*a->get(1), what), number(*a->get(2), what)};
  }

  glm::dvec4 color4(const toml::node& n, const std::string& what) const {
    const toml::array* a = n.as_array();
    if (!a || (a->size() != 3 && a->size() != 4)) fail(n, what + " must be [r, g, b] or [r, g, b, a] in 0..1");
    glm::dvec4 c(1.0);
    for (std::size_t i = 0; i < a->size(); ++i) c[static_cast<int>(i)] = number(*a->get(i), what);
    return c;
  }

private:
  std::string m_file;
};

void readParameters(const Reader& r, const toml::table& t, std::vector<ParameterRange>& into) {
  for (auto&& [key, node] : t) {
    ParameterRange p;
    p.name = std::string(key.str());
    if (node.is_number()) {
      p.value = r.number(node, "parameter " + p.name);
      p.min = std::min(0.0, p.value);
      p.max = std::max(1.0, 2.0 * p.value);
    } else {
      const toml::table& pt = r.table(node, "parameter " + p.name);
      r.allowOnly(pt, {"value", "min", "max"}, "parameter " + p.name);
      if (!pt.contains("value")) r.fail(node, "parameter " + p.name + " needs a value");
      p.value = r.number(*pt.get("value"), "value");
      p.min = pt.contains("min") ? r.number(*pt.get("min"), "min") : std::min(0.0, p.value);
      p.max = pt.contains("max") ? r.number(*pt.get("max"), "max") : std::max(1.0, 2.0 * p.value);
      if (!(p.min <= p.value && p.value <= p.max)) r.fail(node, "parameter " + p.name + ": need min <= value <= max");
    }
    into.push_back(p);
  }
}

void readClip(const Reader& r, const toml::table& t, Scene& s) {
  r.allowOnly(t, {"shape", "radius", "center", "half_extent"}, "[clip]");
  if (const toml::node* n = t.get("shape")) {
    const std::string shape = r.string(*n, "clip shape");
    if (shape == "sphere") s.clip.shape = ClipShape::Sphere;
    else if (shape == "box") s.clip.shape = ClipShape::Box;
    else if (shape == "none") s.clip.shape = ClipShape::None;
    else r.fail(*n, "clip shape must be \"sphere\", \"box\" or \"none\"");
  }
  if (const toml::node* n = t.get("radius")) {
    s.clip.radius = r.number(*n, "clip radius");
    if (!(s.clip.radius > 0.0)) r.fail(*n, "clip radius must be positive");
    s.clip.halfExtent = glm::dvec3(s.clip.radius);
  }
  if (const toml::node* n = t.get("center")) s.clip.center = r.vec3(*n, "clip center");
  if (const toml::node* n = t.get("half_extent")) s.clip.halfExtent = r.vec3(*n, "clip half_extent");
}

void readCamera(const Reader& r, const toml::table& t, Scene& s) {
  r.allowOnly(t, {"projection", "fov", "ortho_height", "eye", "target", "up", "pixel_grid"}, "[camera]");
  Projection projection = Projection::Perspective;
  if (const toml::node* n = t.get("projection")) {
    const std::string p = r.string(*n, "camera projection");
    if (p == "orthographic") projection = Projection::Orthographic;
    else if (p != "perspective") r.fail(*n, "camera projection must be \"perspective\" or \"orthographic\"");
  }
  double fov = 30.0;
  if (const toml::node* n = t.get("fov")) fov = r.number(*n, "camera fov");
  Camera cam = defaultCamera(s.clip, projection, fov);
  if (const toml::node* n = t.get("ortho_height")) cam.orthoHeight = r.number(*n, "camera ortho_height");
  if (const toml::node* n = t.get("target")) cam.target = r.vec3(*n, "camera target");
  if (const toml::node* n = t.get("eye")) cam.eye = r.vec3(*n, "camera eye");
  if (const toml::node* n = t.get("up")) cam.up = r.vec3(*n, "camera up");
  if (const toml::node* n = t.get("pixel_grid")) {
    if (!parsePixelGrid(r.string(*n, "camera pixel_grid"), cam.pixelGrid))
      r.fail(*n, "camera pixel_grid must be \"centers\" or \"corners\" (jsurf's)");
  }
  s.camera = cam;
}

void readMaterial(const Reader& r, const toml::table& t, Material& m, const std::string& where) {
  r.allowOnly(t, {"color", "ambient", "diffuse", "specular", "shininess"}, where);
  if (const toml::node* n = t.get("color")) m.color = glm::dvec3(r.color4(*n, where + " color"));
  if (const toml::node* n = t.get("ambient")) m.ambient = r.number(*n, "ambient");
  if (const toml::node* n = t.get("diffuse")) m.diffuse = r.number(*n, "diffuse");
  if (const toml::node* n = t.get("specular")) m.specular = r.number(*n, "specular");
  if (const toml::node* n = t.get("shininess")) m.shininess = r.number(*n, "shininess");
}

void readMaterials(const Reader& r, const toml::node& n, Material& front, Material& back) {
  const toml::table& mt = r.table(n, "[material]");
  r.allowOnly(mt, {"front", "back"}, "[material]");
  if (const toml::node* f = mt.get("front"))
    readMaterial(r, r.table(*f, "[material.front]"), front, "[material.front]");
  if (const toml::node* b = mt.get("back")) readMaterial(r, r.table(*b, "[material.back]"), back, "[material.back]");
}

double readOpacity(const Reader& r, const toml::node& n) {
  const double v = r.number(n, "opacity");
  if (!(v >= 0.0 && v <= 1.0)) r.fail(n, "opacity must be in 0..1 (1: opaque, 0: invisible)");
  return v;
}

// [[surface]] tables: each a formula with its own parameters (after the scene's shared
// [parameters]), material and opacity. The first becomes the scene's own fields.
void readSurfaces(const Reader& r, const toml::node& node, Scene& s) {
  const toml::array* a = node.as_array();
  if (!a || a->empty()) r.fail(node, "surface must be an array of tables: [[surface]] with a formula each");
  if (a->size() > static_cast<std::size_t>(kMaxSurfaces))
    r.fail(*a->get(kMaxSurfaces), "at most " + std::to_string(kMaxSurfaces) + " [[surface]] tables: remove some");
  const std::vector<ParameterRange> shared = s.parameters;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& sn = *a->get(i);
    const toml::table& st = r.table(sn, "[[surface]]");
    r.allowOnly(st, {"formula", "parameters", "material", "opacity", "visible"}, "[[surface]]");
    if (!st.contains("formula")) r.fail(sn, "[[surface]] needs a formula = \"...\"");
    SceneSurface surface{"", shared, s.shading.front, s.shading.back, 1.0, true};
    surface.formula = r.string(*st.get("formula"), "formula");
    s.formulaOrigins.push_back(r.where(*st.get("formula")));
    if (const toml::node* n = st.get("parameters")) {
      std::vector<ParameterRange> own;
      readParameters(r, r.table(*n, "[surface.parameters]"), own);
      for (const ParameterRange& p : own) {
        auto same = std::find_if(surface.parameters.begin(), surface.parameters.end(),
                                 [&](const ParameterRange& q) { return q.name == p.name; });
        if (same != surface.parameters.end()) *same = p;
        else surface.parameters.push_back(p);
      }
    }
    if (const toml::node* n = st.get("material")) readMaterials(r, *n, surface.front, surface.back);
    if (const toml::node* n = st.get("opacity")) surface.opacity = readOpacity(r, *n);
    if (const toml::node* n = st.get("visible")) {
      if (!n->is_boolean()) r.fail(*n, "visible must be true or false");
      surface.visible = n->as_boolean()->get();
    }
    if (i == 0) s.setSurface(0, surface);
    else s.moreSurfaces.push_back(surface);
  }
}

void readLights(const Reader& r, const toml::node& node, Scene& s) {
  const toml::array* a = node.as_array();
  if (!a) r.fail(node, "light must be an array of tables: [[light]]");
  s.shading.lights.clear();
  for (const toml::node& ln : *a) {
    const toml::table& lt = r.table(ln, "[[light]]");
    r.allowOnly(lt, {"direction", "color"}, "[[light]]");
    Light l;
    if (!lt.contains("direction")) r.fail(ln, "[[light]] needs a direction (camera space, toward the light)");
    l.direction = r.vec3(*lt.get("direction"), "light direction");
    if (const toml::node* n = lt.get("color")) l.color = r.vec3(*n, "light color");
    if (s.shading.lights.size() == static_cast<std::size_t>(kMaxLights))
      r.fail(ln, "at most " + std::to_string(kMaxLights) + " [[light]] tables: remove some");
    s.shading.lights.push_back(l);
  }
}

} // namespace

namespace {

// The line of parameter name's declaration: in [parameters], else in a [[surface]]'s.
int declarationLine(const toml::table& root, const std::string& name) {
  const auto in = [&](const toml::node* parameters) -> const toml::node* {
    const toml::table* t = parameters ? parameters->as_table() : nullptr;
    return t ? t->get(name) : nullptr;
  };
  if (const toml::node* n = in(root.get("parameters"))) return static_cast<int>(n->source().begin.line);
  if (const toml::array* surfaces = root.get_as<toml::array>("surface"))
    for (const toml::node& surface : *surfaces)
      if (const toml::table* t = surface.as_table())
        if (const toml::node* n = in(t->get("parameters"))) return static_cast<int>(n->source().begin.line);
  return 1;
}

} // namespace

Scene parseScene(const std::string& text, const std::string& fileName) {
  toml::table root;
  try {
    root = toml::parse(text, fileName);
  } catch (const toml::parse_error& e) {
    throw SceneError(fileName, static_cast<int>(e.source().begin.line), std::string(e.description()));
  }
  const Reader r(fileName);
  r.allowOnly(root,
              {"name", "title", "formula", "description", "source", "parameters", "clip", "camera", "material", "light",
               "background", "opacity", "surface", "intersection_lines"},
              "the scene");
  Scene s;
  const toml::node* surfaces = root.get("surface");
  if (surfaces) {
    for (const char* key : {"formula", "material", "opacity"})
      if (const toml::node* n = root.get(key))
        r.fail(*n, std::string("'") + key + "' belongs in the [[surface]] tables when a scene has them");
  } else if (!root.contains("formula")) {
    throw SceneError(fileName, 1, "scene has no formula: add formula = \"...\" (or [[surface]] tables)");
  } else {
    s.formula = r.string(*root.get("formula"), "formula");
    s.formulaOrigins = {r.where(*root.get("formula"))};
  }
  if (const toml::node* n = root.get("name")) s.name = r.string(*n, "name");
  if (const toml::node* n = root.get("title")) s.title = r.string(*n, "title");
  if (const toml::node* n = root.get("description")) s.description = r.string(*n, "description");
  if (const toml::node* n = root.get("source")) s.source = r.string(*n, "source");
  if (const toml::node* n = root.get("parameters")) readParameters(r, r.table(*n, "[parameters]"), s.parameters);
  if (const toml::node* n = root.get("clip")) readClip(r, r.table(*n, "[clip]"), s);
  if (const toml::node* n = root.get("camera")) readCamera(r, r.table(*n, "[camera]"), s);
  if (const toml::node* n = root.get("material")) readMaterials(r, *n, s.shading.front, s.shading.back);
  if (const toml::node* n = root.get("opacity")) s.opacity = readOpacity(r, *n);
  if (const toml::node* n = root.get("light")) readLights(r, *n, s);
  if (const toml::node* n = root.get("background")) s.shading.background = r.color4(*n, "background");
  if (surfaces) readSurfaces(r, *surfaces, s);
  if (const toml::node* n = root.get("intersection_lines")) {
    if (!n->is_boolean()) r.fail(*n, "intersection_lines must be true or false");
    s.intersectionLines = n->as_boolean()->get();
  }
  checkDeclaredParameters(s, fileName, [&](const std::string& name) { return declarationLine(root, name); });
  return s;
}

namespace {

toml::array tomlVector(const glm::dvec3& v) { return toml::array{v.x, v.y, v.z}; }

toml::table tomlMaterial(const Material& m) {
  return toml::table{{"color", tomlVector(m.color)},
                     {"ambient", m.ambient},
                     {"diffuse", m.diffuse},
                     {"specular", m.specular},
                     {"shininess", m.shininess}};
}

toml::table tomlParameters(const std::vector<ParameterRange>& parameters) {
  toml::table params;
  for (const ParameterRange& p : parameters)
    params.insert(p.name, toml::table{{"value", p.value}, {"min", p.min}, {"max", p.max}});
  return params;
}

toml::table tomlMaterials(const Material& front, const Material& back) {
  return toml::table{{"front", tomlMaterial(front)}, {"back", tomlMaterial(back)}};
}

} // namespace

std::string sceneToToml(const Scene& s) {
  toml::table root;
  if (!s.name.empty()) root.insert("name", s.name);
  if (!s.title.empty()) root.insert("title", s.title);
  if (s.moreSurfaces.empty()) { // the one-surface form, as the gallery's files are written
    root.insert("formula", s.formula);
    root.insert("parameters", tomlParameters(s.parameters));
    root.insert("material", tomlMaterials(s.shading.front, s.shading.back));
    if (s.opacity < 1.0) root.insert("opacity", s.opacity);
  } else {
    toml::array surfaces;
    for (int i = 0; i < s.surfaceCount(); ++i) {
      const SceneSurface f = s.surface(i);
      toml::table t{{"formula", f.formula},
                    {"parameters", tomlParameters(f.parameters)},
                    {"material", tomlMaterials(f.front, f.back)},
                    {"opacity", f.opacity}};
      if (!f.visible) t.insert("visible", false);
      surfaces.push_back(std::move(t));
    }
    root.insert("surface", std::move(surfaces));
  }
  if (s.intersectionLines) root.insert("intersection_lines", true);
  const char* shape = s.clip.shape == ClipShape::Sphere ? "sphere" : s.clip.shape == ClipShape::Box ? "box" : "none";
  root.insert("clip", toml::table{{"shape", shape},
                                  {"radius", s.clip.radius},
                                  {"center", tomlVector(s.clip.center)},
                                  {"half_extent", tomlVector(s.clip.halfExtent)}});
  const Camera c = s.effectiveCamera();
  root.insert("camera",
              toml::table{{"projection", c.projection == Projection::Perspective ? "perspective" : "orthographic"},
                          {"fov", c.fovYDegrees},
                          {"ortho_height", c.orthoHeight},
                          {"eye", tomlVector(c.eye)},
                          {"target", tomlVector(c.target)},
                          {"up", tomlVector(c.up)}});
  if (c.pixelGrid != PixelGrid::Centers) root["camera"].as_table()->insert("pixel_grid", pixelGridName(c.pixelGrid));
  toml::array lights;
  for (const Light& l : s.shading.lights)
    lights.push_back(toml::table{{"direction", tomlVector(l.direction)}, {"color", tomlVector(l.color)}});
  root.insert("light", lights);
  const glm::dvec4& bg = s.shading.background;
  root.insert("background", toml::array{bg.r, bg.g, bg.b, bg.a});
  std::ostringstream out;
  out << root;
  return out.str();
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::ios_base::failure("cannot read scene file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  Scene s = parseScene(text.str(), path);
  if (s.name.empty()) {
    const std::size_t slash = path.find_last_of('/');
    std::string base = path.substr(slash == std::string::npos ? 0 : slash + 1);
    s.name = base.substr(0, base.rfind('.'));
  }
  return s;
}

std::string compactTestFormula(int d) {
  if (d == 1) return "x+y+z";
  if (d == 2) return "x^2+y^2+z^2-1";
  const std::string e = std::to_string(d);
  return "x^" + e + "+y^" + e + "+z^" + e + "+x*y*z-1";
}

Scene compactTestScene(int d) {
  Scene s;
  s.name = "compact-" + std::to_string(d);
  s.formula = compactTestFormula(d);
  s.clip.radius = 1.5;
  return s;
}

} // namespace sc
