// The page's module: what src/web/page/page.js calls (ccall), one scene at a time. The GPU
// renderer runs on a WebGL2 context of the page's hidden canvas (#surfcast-gl), with the same
// passes, certified float and CPU repair as the command (`--gl egl-es` is the same programs on
// a native OpenGL ES 3.0 context); the image comes back as RGBA8 bytes that the page puts on its
// visible canvas. Every answer is a JSON object ({"ok": true, ...} or {"ok": false, "error"}),
// and a failed step keeps the last good scene (a typo in the formula field never blanks it).
#include "app/gallery.h"
#include "app/scene_compile.h"
#include "app/viewer/orbit_camera.h"
#include "core/expr/parser.h"
#include "core/expr/polynomial.h"
#include "core/jsurf.h"
#include "core/number_text.h"
#include "core/pick.h"
#include "core/scene.h"
#include "gl/gl_api.h"
#include "render/gpu/gpu_renderer.h"
#include "web/web_json.h"

#include <emscripten/emscripten.h>
#include <emscripten/html5.h>
#include <emscripten/html5_webgl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace sc::web {
namespace {

struct Page {
  EMSCRIPTEN_WEBGL_CONTEXT_HANDLE context = 0;
  std::unique_ptr<GpuRenderer> gpu;
  std::string renderer; // GL_RENDERER / GL_VERSION
  Scene scene;
  std::unique_ptr<app::CompiledScene> compiled;
  app::OrbitCamera orbit;
  std::vector<unsigned char> pixels; // the last frame, RGBA8, rows from the top
  int width = 0, height = 0;
  std::string answer; // the last JSON answer (its c_str() is what JS reads)
  // Every parameter the page has shown, with its last value and range: a formula edit keeps
  // them across a typo and across surfaces, as the viewer does (knownParameters there).
  std::vector<ParameterRange> knownParameters;
};

void rememberParameters(Page& p) {
  for (int i = 0; i < p.scene.surfaceCount(); ++i)
    for (const ParameterRange& r : p.scene.parametersOf(i)) rememberParameter(p.knownParameters, r);
}

Page& page() {
  static Page p;
  return p;
}

const char* answer(const std::string& json) {
  page().answer = json;
  return page().answer.c_str();
}

const char* failure(const std::string& what) { return answer(Json().put("ok", false).put("error", what).str()); }

// A formula's error with where it is, for the caret under the field.
const char* formulaFailure(const expr::FormulaError& e) {
  return answer(Json().put("ok", false).put("error", e.what()).put("column", e.column()).put("length", e.length()).str());
}

// "#rrggbb" of a colour in [0,1]^3, and back (the page's colour inputs); false where text is none.
std::string hexColor(const glm::dvec3& c) {
  char buf[8];
  const auto byte = [](double v) { return static_cast<unsigned>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.x), byte(c.y), byte(c.z));
  return buf;
}
bool parseHexColor(const std::string& text, glm::dvec3& out) {
  unsigned r = 0, g = 0, b = 0;
  if (text.size() != 7 || std::sscanf(text.c_str(), "#%2x%2x%2x", &r, &g, &b) != 3) return false;
  out = glm::dvec3(r, g, b) / 255.0;
  return true;
}

// What the page shows of a scene: its name, degree, every surface (formula, colours, opacity)
// and the parameters of all of them, once each.
std::string describeScene(const Page& p) {
  Json params = Json::array(), surfaces = Json::array();
  std::vector<std::string> seen;
  for (int i = 0; i < p.scene.surfaceCount(); ++i) {
    const SceneSurface f = p.scene.surface(i);
    surfaces.push(Json()
                      .put("formula", f.formula)
                      .put("front", hexColor(f.front.color))
                      .put("back", hexColor(f.back.color))
                      .put("opacity", f.opacity));
    for (const ParameterRange& r : f.parameters) {
      if (std::find(seen.begin(), seen.end(), r.name) != seen.end()) continue;
      seen.push_back(r.name);
      params.push(Json().put("name", r.name).put("value", r.value).put("min", r.min).put("max", r.max));
    }
  }
  return Json()
      .put("ok", true)
      .put("name", p.scene.name)
      .put("title", p.scene.title)
      .put("formula", p.scene.formula)
      .put("degree", p.compiled->degree)
      .put("surfaces", surfaces)
      .put("parameters", params)
      .str();
}

// Surface i of the page's scene, or null where there is none.
bool hasSurface(const Page& p, int i) { return p.compiled && i >= 0 && i < p.scene.surfaceCount(); }

// Compiles `scene`; on success it becomes the page's scene (the view reset where asked).
const char* adopt(Scene scene, bool resetView) {
  Page& p = page();
  try {
    auto compiled = std::make_unique<app::CompiledScene>(app::compileScene(scene));
    p.scene = std::move(scene);
    p.compiled = std::move(compiled);
    rememberParameters(p);
    if (resetView) p.orbit.reset(p.scene.effectiveCamera(), p.scene.clip.radius, p.scene.clip.center);
    return answer(describeScene(p));
  } catch (const app::UserError& e) {
    return failure(e.message);
  } catch (const std::exception& e) {
    return failure(e.what());
  }
}

} // namespace
} // namespace sc::web

using namespace sc;
using namespace sc::web;

extern "C" {

// Creates the WebGL2 context on the canvas `selector` names and the GPU renderer on it.
EMSCRIPTEN_KEEPALIVE const char* sc_start(const char* selector) {
  // The gallery's scene files are embedded at /assets/surfaces (src/web/CMakeLists.txt): the
  // command's gallery code finds them there through SURFCAST_ASSETS.
  setenv("SURFCAST_ASSETS", "/assets", 0);
  Page& p = page();
  EmscriptenWebGLContextAttributes attrs;
  emscripten_webgl_init_context_attributes(&attrs);
  attrs.majorVersion = 2;
  attrs.minorVersion = 0;
  attrs.depth = false; // the passes draw into their own framebuffers
  attrs.antialias = false;
  p.context = emscripten_webgl_create_context(selector, &attrs);
  if (p.context <= 0) return failure("this browser gives no WebGL2 context: Surfcast's page needs WebGL2");
  emscripten_webgl_make_context_current(p.context);
  for (const char* ext : {"EXT_color_buffer_float"})
    if (!emscripten_webgl_enable_extension(p.context, ext))
      return failure(std::string("this browser's WebGL2 lacks ") + ext + " (float render targets)");
  const std::string missing = gl::loadGl(gl::webglProcAddress);
  if (!missing.empty()) return failure("WebGL2 lacks " + missing);
  const auto str = [](GLenum e) {
    const GLubyte* s = gl::gl.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  p.renderer = str(GL_RENDERER) + " / " + str(GL_VERSION);
  try {
    p.gpu = std::make_unique<GpuRenderer>(GpuPrecision::Auto);
  } catch (const std::exception& e) {
    return failure(e.what());
  }
  // The CPU's threads: navigator.hardwareConcurrency in the threads module, 1 in the other.
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return answer(Json().put("ok", true).put("renderer", p.renderer).put("es", gl::gl.es).put("threads", threads).str());
}

// The gallery: [{"name", "title"}...], the command's (app/gallery.h) from the scene files
// embedded in the module.
EMSCRIPTEN_KEEPALIVE const char* sc_gallery() {
  Json list = Json::array();
  for (const std::string& file : app::galleryFiles()) {
    const Scene s = loadScene(file);
    list.push(Json().put("name", s.name).put("title", s.title));
  }
  return answer(list.str());
}

// A gallery scene by name, its view reset.
EMSCRIPTEN_KEEPALIVE const char* sc_open_gallery(const char* name) {
  try {
    return adopt(app::loadGallerySurface(name), true);
  } catch (const app::UserError& e) {
    return failure(e.message);
  } catch (const std::exception& e) {
    return failure(e.what());
  }
}

// A scene file's text (TOML, or a SURFER .jsurf by its name or content), as dropped on the
// page or carried by a share link; its view reset.
EMSCRIPTEN_KEEPALIVE const char* sc_open_scene(const char* text, const char* fileName) {
  try {
    const std::string name = fileName;
    const std::string body = text;
    const bool jsurf = name.ends_with(".jsurf") || body.find("surface_equation") != std::string::npos;
    std::vector<std::string> unsupported;
    return adopt(jsurf ? parseJsurf(body, name, unsupported) : parseScene(body, name), true);
  } catch (const std::exception& e) {
    return failure(e.what());
  }
}

// Surface i's formula replaced; an error keeps the last good scene and names its column
// ({"ok": false, "error", "column", "length"}).
EMSCRIPTEN_KEEPALIVE const char* sc_set_formula(int surface, const char* formula) {
  Page& p = page();
  if (!hasSurface(p, surface)) return failure("no such surface");
  Scene s = p.scene;
  SceneSurface f = s.surface(surface);
  f.formula = formula;
  try {
    f.parameters = formulaParameters(f.formula, p.knownParameters);
    (void)expr::compileFormula(f.formula, f.parameterValues());
  } catch (const expr::FormulaError& e) {
    return formulaFailure(e);
  } catch (const std::exception& e) {
    return failure(e.what());
  }
  s.setSurface(surface, f);
  if (surface < static_cast<int>(s.formulaOrigins.size())) s.formulaOrigins[surface].clear(); // typed here
  return adopt(std::move(s), false);
}

// Parameter `name` set to value in every surface that has it (the sliders).
EMSCRIPTEN_KEEPALIVE const char* sc_set_parameter(const char* name, double value) {
  Page& p = page();
  if (!p.compiled) return failure("no scene is open yet");
  const std::vector<std::string> names = p.scene.parameterNames();
  if (std::find(names.begin(), names.end(), std::string(name)) == names.end())
    return failure(std::string("the scene has no parameter ") + name);
  Scene s = p.scene;
  s.setParameter(name, value);
  return adopt(std::move(s), false);
}

// Surface i's front and back colours ("#rrggbb") and opacity (0..1).
EMSCRIPTEN_KEEPALIVE const char* sc_set_look(int surface, const char* front, const char* back, double opacity) {
  Page& p = page();
  if (!hasSurface(p, surface)) return failure("no such surface");
  Scene s = p.scene;
  SceneSurface f = s.surface(surface);
  if (!parseHexColor(front, f.front.color) || !parseHexColor(back, f.back.color))
    return failure("a colour is #rrggbb");
  if (!(opacity >= 0.0 && opacity <= 1.0)) return failure("opacity is between 0 and 1");
  f.opacity = opacity;
  s.setSurface(surface, f);
  return adopt(std::move(s), false);
}

// Another surface (up to kMaxSurfaces), drawn with the scene's: its materials those of the last
// surface with the colours turned, so that it is told apart.
EMSCRIPTEN_KEEPALIVE const char* sc_add_surface(const char* formula) {
  Page& p = page();
  if (!p.compiled) return failure("no scene is open yet");
  if (p.scene.surfaceCount() >= kMaxSurfaces)
    return failure("a scene holds at most " + std::to_string(kMaxSurfaces) + " surfaces");
  Scene s = p.scene;
  SceneSurface f = s.surface(s.surfaceCount() - 1);
  f.formula = formula;
  f.front.color = glm::dvec3(f.front.color.z, f.front.color.x, f.front.color.y);
  f.back.color = glm::dvec3(f.back.color.z, f.back.color.x, f.back.color.y);
  f.opacity = 1.0;
  try {
    f.parameters = formulaParameters(f.formula, p.knownParameters);
    s.moreSurfaces.push_back(f);
    (void)expr::compileFormula(f.formula, f.parameterValues());
  } catch (const expr::FormulaError& e) {
    return formulaFailure(e);
  }
  return adopt(std::move(s), false);
}

EMSCRIPTEN_KEEPALIVE const char* sc_remove_surface(int surface) {
  Page& p = page();
  if (!hasSurface(p, surface) || p.scene.surfaceCount() < 2) return failure("the last surface stays");
  Scene s = p.scene;
  s.removeSurface(surface);
  return adopt(std::move(s), false);
}

// Drag: rotate by pixels of a view `height` tall. Wheel/pinch: zoom by steps (positive zooms in)
// toward the surface point under (u, v) in [0,1]^2 (v from the top), or about the centre where
// none is there.
EMSCRIPTEN_KEEPALIVE void sc_rotate(double dx, double dy, int height) { page().orbit.rotate(dx, dy, height); }
EMSCRIPTEN_KEEPALIVE void sc_zoom(double steps, double u, double v) {
  Page& p = page();
  if (!p.compiled) return;
  const Scene s = viewedScene(p.scene, p.orbit);
  std::optional<glm::dvec3> point;
  try {
    const FrustumMap map(s.effectiveCamera(), s.clip, static_cast<double>(std::max(1, p.width)) / std::max(1, p.height));
    point = surfacePointAt(p.compiled->tape, map, u, v);
  } catch (const std::exception&) {
  }
  if (point) p.orbit.zoomAbout(*point, steps);
  else p.orbit.zoom(steps);
}
EMSCRIPTEN_KEEPALIVE void sc_reset_view() {
  Page& p = page();
  p.orbit.reset(p.scene.effectiveCamera(), p.scene.clip.radius, p.scene.clip.center);
}

// Renders the scene at width x height: {"ok", "ms", "rays", "repaired", "undecided", "exact"};
// the image is sc_pixels()'s RGBA8 (rows from the top).
EMSCRIPTEN_KEEPALIVE const char* sc_render(int width, int height) {
  Page& p = page();
  if (!p.gpu) return failure("the page has no WebGL2 renderer (sc_start failed)");
  if (!p.compiled) return failure("no scene is open yet");
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const Scene s = viewedScene(p.scene, p.orbit);
    RenderRequest req = app::sceneRequest(s, *p.compiled, width, height);
    const RenderResult r = p.gpu->render(req);
    p.width = width;
    p.height = height;
    p.pixels.resize(static_cast<std::size_t>(width) * height * 4);
    for (std::size_t i = 0; i < p.pixels.size(); ++i)
      p.pixels[i] = static_cast<unsigned char>(std::clamp(r.color.pixels[i], 0.0f, 1.0f) * 255.0f + 0.5f);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return answer(Json()
                      .put("ok", true)
                      .put("ms", ms)
                      .put("rays", r.stats.rays)
                      .put("repaired", r.stats.repaired)
                      .put("undecided", r.stats.undecided)
                      .put("exact", r.stats.undecided == 0)
                      // Where the frame's time went (docs/benchmarks.md, "The web page"): the
                      // CPU stage (F, G), the certified start in WebAssembly (the bands' T in
                      // double), the GL passes, the repair and the readback.
                      .put("stageMs", 1e3 * (r.stats.sampleSeconds + r.stats.coefficientSeconds))
                      .put("startMs", 1e3 * r.stats.boundSeconds)
                      .put("gpuMs", 1e3 * r.stats.gpuSeconds)
                      .put("repairMs", 1e3 * r.stats.repairSeconds)
                      .put("readbackMs", 1e3 * r.stats.readbackSeconds)
                      .str());
  } catch (const std::exception& e) {
    return failure(e.what());
  }
}

EMSCRIPTEN_KEEPALIVE unsigned char* sc_pixels() { return page().pixels.data(); }

// The scene as shown (its view included) as a scene file: the share link and the saved PNG's
// metadata carry it, so that `surfcast render --from` and the page reproduce the view.
EMSCRIPTEN_KEEPALIVE const char* sc_scene_toml() {
  Page& p = page();
  if (!p.compiled) return failure("no scene is open yet");
  return answer(Json().put("ok", true).put("toml", sceneToToml(viewedScene(p.scene, p.orbit))).str());
}

} // extern "C"
