// surfcast._surfcast: the C++ side of the Python package (src/python/surfcast/__init__.py is the
// public API over it). The same libraries as the surfcast command: scenes and the gallery
// (app), both renderers behind app::RenderSession, image files (io). Nothing here renders on its
// own; it converts: scenes and cameras to and from Python values, results to numpy arrays, C++
// errors to the package's exceptions.
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/memory_limit.h"
#include "app/render_session.h"
#include "app/scene_options.h"
#include "core/expr/error.h"
#include "core/frustum.h"
#include "core/singular_scene.h"
#include "io/image_io.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace py = pybind11;

namespace sc::python {
namespace {

using Vec3 = std::array<double, 3>;

py::tuple toTuple(const glm::dvec3& v) { return py::make_tuple(v.x, v.y, v.z); }
glm::dvec3 fromTuple(const Vec3& v) { return {v[0], v[1], v[2]}; }

// The package's exception classes (surfcast/_errors.py).
py::object errorClass(const char* name) { return py::module_::import("surfcast._errors").attr(name); }

// Raises instance, an exception object, in place of the C++ exception being handled.
[[noreturn]] void raise(const py::object& instance) {
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(instance.ptr())), instance.ptr());
  throw py::error_already_set();
}

[[noreturn]] void raiseFormula(const expr::FormulaError& e, const std::string& source) {
  raise(errorClass("FormulaError")(e.what(), e.column(), source, e.describe(source)));
}

// Runs f, turning the C++ errors of scenes, formulas, GL and sizes into Python exceptions.
template <class F> auto translated(F&& f, const std::string& formula = "") -> decltype(f()) {
  try {
    return f();
  } catch (const expr::FormulaError& e) {
    raiseFormula(e, formula);
  } catch (const SceneError& e) {
    raise(errorClass("SceneError")(e.what()));
  } catch (const app::UserError& e) {
    if (e.code == app::kExitNoRenderer) raise(errorClass("NoContextError")(e.message));
    if (e.code == app::kExitIo) {
      PyErr_SetString(PyExc_OSError, e.message.c_str());
      throw py::error_already_set();
    }
    throw py::value_error(e.message);
  } catch (const std::ios_base::failure& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  } catch (const CameraError& e) {
    throw py::value_error(std::string("camera: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

// A scene and its compiled formula, compiled again only when the formula or a parameter
// changes (CompiledScene holds the tape the renderers run).
struct PyScene {
  PyScene() = default;
  explicit PyScene(Scene s) : scene(std::move(s)) {}
  Scene scene;
  std::shared_ptr<const app::CompiledScene> compiled;
  std::string compiledFor; // formula + parameters the compiled tape belongs to

  // Every surface's formula, parameters and visibility: what the compiled scene depends on.
  std::string key() const {
    std::string k;
    for (int i = 0; i < scene.surfaceCount(); ++i) {
      const SceneSurface f = scene.surface(i);
      k += f.formula + "\n" + std::to_string(f.visible) + std::to_string(f.opacity < 1.0);
      for (const ParameterRange& p : f.parameters) k += ";" + p.name + "=" + std::to_string(p.value);
      k += "\n";
    }
    return k;
  }
  // The compiled scene, shared: a render keeps its own reference while another thread may
  // recompile (a new parameter value) without the GIL.
  std::shared_ptr<const app::CompiledScene> compile() {
    const std::string k = key();
    if (!compiled || compiledFor != k) {
      // The batch budget: no one types here, and a formula's exact degree may take a second.
      try {
        compiled = std::make_shared<app::CompiledScene>(app::compileScene(scene, false, expr::kBatchExpansionBudget));
      } catch (const app::UserError& e) {
        // The first surface's error as the FormulaError itself (its column) for Python, found
        // again on this path only; a later surface's error: ValueError.
        translated(
            [&] { return expr::compileFormula(scene.formula, scene.parameterValues(), expr::kBatchExpansionBudget); },
            scene.formula);
        translated([&]() -> int { throw e; });
      }
      compiledFor = k;
    }
    return compiled;
  }
  Camera& camera() {
    if (!scene.camera) scene.camera = scene.effectiveCamera();
    return *scene.camera;
  }
};

PyScene galleryScene(const std::string& name) {
  return PyScene(translated([&] { return app::loadGallerySurface(name); }));
}

PyScene loadScene(const std::string& path) {
  std::vector<std::string> unsupported;
  PyScene s(translated([&] {
    try {
      return app::loadSceneFile(path, unsupported);
    } catch (const app::UserError& e) {
      // loadSceneFile's bad-input errors are the scene file's ("FILE:LINE: what").
      if (e.code == app::kExitBadInput) raise(errorClass("SceneError")(e.message));
      throw;
    }
  }));
  if (!unsupported.empty()) {
    std::string keys;
    for (const std::string& k : unsupported) keys += (keys.empty() ? "" : ", ") + k;
    PyErr_WarnEx(PyExc_UserWarning, ("surfcast: " + path + ": ignored keys: " + keys).c_str(), 1);
  }
  return s;
}

std::vector<std::tuple<std::string, int, std::string>> gallery() {
  std::vector<std::tuple<std::string, int, std::string>> out;
  for (const std::string& file : app::galleryFiles()) {
    PyScene s = loadScene(file);
    out.emplace_back(s.scene.name, s.compile()->degree, s.scene.title);
  }
  return out;
}

py::dict parameters(const Scene& s) {
  py::dict d;
  for (const ParameterRange& p : s.parameters) d[py::str(p.name)] = p.value;
  return d;
}

// Only names the scene has (Scene::parameterNames): a typo is a ValueError naming the valid
// ones, not a parameter saved into the scene and never used.
void setParameters(PyScene& s, const std::map<std::string, double>& values) {
  for (const auto& [name, value] : values) {
    translated([&] {
      app::checkParameterName(s.scene, name, "params[" + py::repr(py::str(name)).cast<std::string>() + "]");
      return 0;
    });
    if (!std::isfinite(value))
      throw py::value_error("params[" + py::repr(py::str(name)).cast<std::string>() + "] = " + std::to_string(value) +
                            ": give a finite number");
  }
  for (const auto& [name, value] : values) s.scene.setParameter(name, value);
}

// The image as PNG bytes would hold it: H x W x 4 uint8.
py::array_t<std::uint8_t> colorArray(const Image& image) {
  const std::vector<std::uint8_t> bytes = io::quantize8(image);
  py::array_t<std::uint8_t> a({image.height, image.width, image.channels});
  std::memcpy(a.mutable_data(), bytes.data(), bytes.size());
  return a;
}

// One SurfaceBuffers channel as float32 (as the EXR holds it), H x W or H x W x 3.
py::array_t<float> surfaceArray(const SurfaceBuffers& sb, const std::vector<double>& values, int components) {
  std::vector<py::ssize_t> shape{sb.height, sb.width};
  if (components > 1) shape.push_back(components);
  py::array_t<float> a(shape);
  float* out = a.mutable_data();
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = static_cast<float>(values[i]);
  return a;
}

class PyRenderer {
public:
  PyRenderer(const std::string& backend, const std::string& gl, const std::string& precision) {
    app::RendererChoice choice;
    choice.renderer = backend;
    choice.gl = gl;
    choice.precision = precision;
    m_session = translated([&] { return std::make_unique<app::RenderSession>(choice); });
    m_gpu = backend != "cpu";
  }

  // (color, depth, position, normal): the last three None unless surface.
  py::tuple render(PyScene& s, int width, int height, int aa, bool surface) {
    const std::shared_ptr<const app::CompiledScene> compiled = s.compile();
    RenderRequest req = app::sceneRequest(s.scene, *compiled, width, height);
    req.supersampling = aa;
    req.surfaceBuffers = surface;
    try {
      app::checkMemory(req, m_gpu, surface ? 11 : 4, 0.0); // RGBA, depth, position, normal
    } catch (const app::UserError& e) {
      PyErr_SetString(PyExc_MemoryError, e.message.c_str());
      throw py::error_already_set();
    }
    RenderResult result;
    std::exception_ptr error;
    {
      py::gil_scoped_release release; // other Python threads run while this one renders
      try {
        // One render at a time on a renderer (its GL context, its buffers): a second thread's
        // call waits here, without the GIL, and then draws its own image.
        const std::lock_guard<std::mutex> lock(m_mutex);
        result = m_session->render(req);
      } catch (...) {
        error = std::current_exception(); // turned into a Python exception with the GIL held
      }
    }
    if (error) translated([&]() -> int { std::rethrow_exception(error); });
    if (!surface) return py::make_tuple(colorArray(result.color), py::none(), py::none(), py::none());
    const SurfaceBuffers& sb = result.surface;
    return py::make_tuple(colorArray(result.color), surfaceArray(sb, sb.depth, 1), surfaceArray(sb, sb.position, 3),
                          surfaceArray(sb, sb.normal, 3));
  }

  std::string description() const { return m_session->description(); }

private:
  std::unique_ptr<app::RenderSession> m_session;
  bool m_gpu = true; // whether it may draw on the GPU (the larger targets: memory_estimate.h)
  std::mutex m_mutex;
};

// PNG (or any format the CLI writes) of an H x W x 4 uint8 array, with the scene's metadata.
void writeImage(const std::string& path, py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> pixels,
                PyScene* scene, int aa, const std::string& renderer) {
  if (pixels.ndim() != 3 || pixels.shape(2) != 4)
    throw py::value_error("write_png: the image must be an H x W x 4 uint8 array");
  const int height = static_cast<int>(pixels.shape(0)), width = static_cast<int>(pixels.shape(1));
  Image image(width, height, 4);
  const std::uint8_t* in = pixels.data();
  // Back to associated alpha, as the renderers give it (quantize8 divides by alpha again).
  for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
    const float alpha = in[i + 3] / 255.0f;
    for (std::size_t c = 0; c < 3; ++c) image.pixels[i + c] = in[i + c] / 255.0f * alpha;
    image.pixels[i + 3] = alpha;
  }
  io::Metadata metadata;
  if (scene) metadata = app::renderMetadata(scene->scene, scene->compile()->degree, width, height, aa, renderer);
  translated([&] {
    io::writeImage(path, image, metadata, {"R", "G", "B", "A"});
    return 0;
  });
}

void bindValues(py::module_& m) {
  py::class_<Camera>(m, "Camera", "The camera: eye, target, up, fov (perspective) or ortho_height (orthographic).")
      .def_property(
          "eye", [](const Camera& c) { return toTuple(c.eye); }, [](Camera& c, const Vec3& v) { c.eye = fromTuple(v); })
      .def_property(
          "target", [](const Camera& c) { return toTuple(c.target); },
          [](Camera& c, const Vec3& v) { c.target = fromTuple(v); })
      .def_property(
          "up", [](const Camera& c) { return toTuple(c.up); }, [](Camera& c, const Vec3& v) { c.up = fromTuple(v); })
      .def_property(
          "fov", [](const Camera& c) { return c.fovYDegrees; },
          [](Camera& c, double v) {
            c.fovYDegrees = v;
            c.projection = Projection::Perspective;
          },
          "Vertical field of view in degrees; setting it makes the camera perspective.")
      .def_property(
          "ortho_height", [](const Camera& c) { return c.orthoHeight; },
          [](Camera& c, double v) {
            c.orthoHeight = v;
            c.projection = Projection::Orthographic;
          },
          "Height of the view in world units; setting it makes the camera orthographic.")
      .def_property_readonly("orthographic", [](const Camera& c) { return c.projection == Projection::Orthographic; })
      .def_property(
          "pixel_grid", [](const Camera& c) { return pixelGridName(c.pixelGrid); },
          [](Camera& c, const std::string& grid) {
            if (!parsePixelGrid(grid, c.pixelGrid))
              throw py::value_error("pixel_grid '" + grid + "': expected 'centers' or 'corners' (jsurf's)");
          },
          "Where pixels sample the view: 'centers' (pixel x at (x + 0.5) / W) or 'corners' (at x / (W - 1), as "
          "jsurf and SURFER do; .jsurf files open so).");

  py::class_<ClipVolume>(m, "Clip", "The clip volume: a sphere (center, radius), a box (center, half_extent) or none.")
      .def_property(
          "shape",
          [](const ClipVolume& c) {
            return std::string(c.shape == ClipShape::Sphere ? "sphere" : c.shape == ClipShape::Box ? "box" : "none");
          },
          [](ClipVolume& c, const std::string& v) {
            if (v == "sphere") c.shape = ClipShape::Sphere;
            else if (v == "box") c.shape = ClipShape::Box;
            else if (v == "none") c.shape = ClipShape::None;
            else throw py::value_error("clip shape must be 'sphere', 'box' or 'none', not '" + v + "'");
          })
      .def_property(
          "center", [](const ClipVolume& c) { return toTuple(c.center); },
          [](ClipVolume& c, const Vec3& v) { c.center = fromTuple(v); })
      .def_readwrite("radius", &ClipVolume::radius)
      .def_property(
          "half_extent", [](const ClipVolume& c) { return toTuple(c.halfExtent); },
          [](ClipVolume& c, const Vec3& v) { c.halfExtent = fromTuple(v); });

  py::class_<Material>(m, "Material", "One side's material: color (r, g, b) in 0..1 and Blinn-Phong terms.")
      .def_property(
          "color", [](const Material& x) { return toTuple(x.color); },
          [](Material& x, const Vec3& v) { x.color = fromTuple(v); })
      .def_readwrite("ambient", &Material::ambient)
      .def_readwrite("diffuse", &Material::diffuse)
      .def_readwrite("specular", &Material::specular)
      .def_readwrite("shininess", &Material::shininess);

  py::class_<Light>(m, "Light", "A directional light: direction toward it in camera space, and its color.")
      .def(py::init([](const Vec3& direction, const Vec3& color) {
             return Light{fromTuple(direction), fromTuple(color)};
           }),
           py::arg("direction"), py::arg("color") = Vec3{1.0, 1.0, 1.0})
      .def_property(
          "direction", [](const Light& l) { return toTuple(l.direction); },
          [](Light& l, const Vec3& v) { l.direction = fromTuple(v); })
      .def_property(
          "color", [](const Light& l) { return toTuple(l.color); },
          [](Light& l, const Vec3& v) { l.color = fromTuple(v); });
}

// The first surface's singular points in the clip volume (core/singular_scene.h) as plain
// values; __init__.py makes the numpy array. The GIL is released while the search runs.
py::dict singularPoints(PyScene& s, int depth, double timeout) {
  const std::shared_ptr<const app::CompiledScene> compiled = s.compile();
  if (compiled->bound.degree < 2) throw py::value_error("a surface of degree 1 has no singular points");
  const expr::ExpansionResult ex = expr::expandDegree(compiled->bound.folded, expr::kBatchExpansionBudget);
  if (!ex.complete) throw py::value_error("the formula is too large to expand for the singular points' search");
  SingularOptions options;
  options.leastDepth = depth;
  options.tape = &compiled->tape;
  SingularReport r;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    if (timeout > 0.0)
      options.progress = [start, timeout](const SingularProgress&) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < timeout;
      };
    r = singularPointsIn(ex.terms, compiled->bound.degree, s.scene.clip, options);
  }
  py::list points, curves;
  for (const SingularPoint& p : r.points)
    points.append(py::make_tuple(p.position.x, p.position.y, p.position.z, singularKindName(p.kind), p.fBound, true));
  for (const UndecidedSet& u : r.undecided)
    points.append(py::make_tuple(u.point.x, u.point.y, u.point.z, singularKindName(u.kind), u.fBound, false));
  for (const UndecidedSet& c : r.curves) {
    py::dict d;
    d["boxes"] = c.boxes;
    d["low"] = toTuple(c.low);
    d["high"] = toTuple(c.high);
    py::list centres;
    for (const glm::dvec3& q : c.centres) centres.append(toTuple(q));
    d["centres"] = centres;
    curves.append(d);
  }
  py::dict out;
  out["points"] = points;
  out["curves"] = curves;
  out["undecided"] = r.undecided.size() + r.around.size();
  out["complete"] = r.complete;
  out["summary"] = r.summary();
  out["seconds"] = r.seconds;
  return out;
}

void bindScene(py::module_& m) {
  py::class_<PyScene>(m, "_Scene")
      .def(py::init([](const std::string& formula) {
        PyScene s;
        s.scene.name = "formula";
        s.scene.formula = formula;
        return s;
      }))
      .def_static("gallery", &galleryScene)
      .def_static("load", &loadScene)
      .def("copy", [](const PyScene& s) { return s; })
      .def_property(
          "name", [](const PyScene& s) { return s.scene.name; },
          [](PyScene& s, const std::string& v) { s.scene.name = v; })
      .def_property(
          "title", [](const PyScene& s) { return s.scene.title; },
          [](PyScene& s, const std::string& v) { s.scene.title = v; })
      .def_property(
          "formula", [](const PyScene& s) { return s.scene.formula; },
          [](PyScene& s, const std::string& v) { s.scene.formula = v; })
      .def_property_readonly("params", [](const PyScene& s) { return parameters(s.scene); })
      .def("set_params", &setParameters)
      .def_property_readonly("camera", &PyScene::camera, py::return_value_policy::reference_internal)
      .def("set_camera", [](PyScene& s, const Camera& c) { s.scene.camera = c; })
      .def_property_readonly(
          "clip", [](PyScene& s) -> ClipVolume& { return s.scene.clip; }, py::return_value_policy::reference_internal)
      .def("set_clip", [](PyScene& s, const ClipVolume& c) { s.scene.clip = c; })
      .def_property_readonly(
          "front", [](PyScene& s) -> Material& { return s.scene.shading.front; },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "back", [](PyScene& s) -> Material& { return s.scene.shading.back; },
          py::return_value_policy::reference_internal)
      .def_property(
          "lights", [](const PyScene& s) { return s.scene.shading.lights; },
          [](PyScene& s, const std::vector<Light>& v) {
            if (v.size() > static_cast<std::size_t>(kMaxLights))
              throw py::value_error("a scene has at most " + std::to_string(kMaxLights) + " lights");
            s.scene.shading.lights = v;
          })
      .def_property(
          "background",
          [](const PyScene& s) {
            const glm::dvec4& b = s.scene.shading.background;
            return std::array<double, 4>{b.r, b.g, b.b, b.a};
          },
          [](PyScene& s, const std::array<double, 4>& v) {
            s.scene.shading.background = {v[0], v[1], v[2], v[3]};
          })
      .def_property_readonly("degree", [](PyScene& s) { return s.compile()->degree; })
      .def("to_toml", [](const PyScene& s) { return sceneToToml(s.scene); })
      .def("check", [](PyScene& s) { s.compile(); })
      .def("singular_points", &singularPoints);
}

} // namespace
} // namespace sc::python

PYBIND11_MODULE(_surfcast, m) {
  using namespace sc::python;
  m.doc() = "Surfcast's C++ core: use the surfcast package, not this module.";
  bindValues(m);
  bindScene(m);
  py::class_<PyRenderer>(m, "_Renderer")
      .def(py::init<const std::string&, const std::string&, const std::string&>())
      .def("render", &PyRenderer::render)
      .def_property_readonly("description", &PyRenderer::description);
  m.def("gallery", &gallery);
  m.def("write_image", &writeImage, py::arg("path"), py::arg("pixels"), py::arg("scene").none(true), py::arg("aa"),
        py::arg("renderer"));
  m.def("read_metadata",
        [](const std::string& path) { return translated([&] { return sc::io::readMetadata(path); }); });
  m.def("turned_camera", [](const sc::Camera& c, double turns) { return sc::turnedAboutUp(c, turns); });
}
