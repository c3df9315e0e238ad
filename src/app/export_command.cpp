// surfcast export: a scene for another program. jsurf: a SURFER/jsurf file with the same view,
// parameters, colours and lights (core/jsurf.h), which SURFER opens as Surfcast shows it. surf
// and povray: input for the peers Surfcast is measured against (bench/peers). surf: a surf
// script (surf-alggeo, and `surfcast surf`/`render SCRIPT.pic`) with the scene's view, clip
// volume, colours and size, so that it round-trips (surf shades with its own lights). povray: a
// POV-Ray scene with a `poly` object: the same surface, clip sphere and image size with an
// orthographic camera looking down -z, agreeing in content, not in viewpoint.
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/gallery.h"
#include "app/scene_options.h"
#include "core/expr/expand.h"
#include "core/expr/parser.h"
#include "core/expr/polynomial.h"
#include "core/jsurf.h"
#include "core/number_text.h"
#include "io/atomic_file.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace sc::app {
namespace {

// surf: `double NAME = VALUE;` per parameter, the formula as typed, and the scene's view as
// surf's (core/surf_script.h): the surface moved by -target (origin_*), turned so that the
// camera's right, up and back are x, y and z (rot_x, rot_y, rot_z: surf turns by
// R_z R_x R_y(-rot_y)), and shrunk (scale_*) so that the view's shorter side at the target is
// surf's [-10, 10]; a perspective camera becomes surf's central one at spec_z, the clip volume
// surf's ball, cube or none in those units. The colours are the scene's; surf shades with its
// own lights.
// The formula in surf's language, which reads -x^2 as (-x)^2 and a^b^c as (a^b)^c: every
// operation in parentheses (printFormula's form), and pi and phi as their values (surf has no
// names for them). Parameters keep their names (declared as doubles before).
std::string surfFormula(const std::string& formula) {
  expr::Tree t = expr::parse(formula);
  for (expr::Node& n : t.nodes)
    if (n.kind == expr::NodeKind::Constant) {
      n.kind = expr::NodeKind::Number;
      n.name.clear();
    }
  return expr::printFormula(t);
}

std::string surfScript(const Scene& s, int width, int height, const std::string& image) {
  const Camera c = s.effectiveCamera();
  const glm::dvec3 back = glm::normalize(c.eye - c.target);
  const glm::dvec3 right = glm::normalize(glm::cross(c.up, back));
  const glm::dvec3 up = glm::cross(back, right);
  // R's rows are right, up, back; R = R_z(gamma) R_x(alpha) R_y(beta): its third row is
  // (-cos(alpha) sin(beta), sin(alpha), cos(alpha) cos(beta)), and R[0][1] / R[1][1] =
  // -sin(gamma) / cos(gamma).
  const double alpha = std::asin(std::clamp(back.y, -1.0, 1.0));
  const double beta = std::atan2(-back.x, back.z);
  const double gamma = std::atan2(-right.y, up.y);
  const double halfSurf = 10.0 * std::max(1.0, static_cast<double>(height) / width); // surf's half height
  const double distance = glm::length(c.eye - c.target);
  const bool central = c.projection == Projection::Perspective;
  const double half = central ? distance * std::tan(0.5 * c.fovYDegrees * M_PI / 180.0) : 0.5 * c.orthoHeight;
  const double scale = half / halfSurf; // surf divides by it
  const glm::dvec3 d = s.clip.center - c.target;
  const glm::dvec3 center = glm::dvec3(glm::dot(d, right), glm::dot(d, up), glm::dot(d, back)) / scale;
  std::ostringstream o;
  o << "width = " << width << ";\nheight = " << height << ";\n";
  for (const ParameterRange& p : s.parameters) o << "double " << p.name << " = " << exactDecimal(p.value) << ";\n";
  const auto rgb = [&](const char* name, const glm::dvec3& v) {
    for (int a = 0; a < 3; ++a)
      o << name << "_" << (a == 0 ? "red" : a == 1 ? "green" : "blue") << " = "
        << std::lround(255.0 * std::clamp(v[a], 0.0, 1.0)) << ";\n";
  };
  o << "surface = " << surfFormula(s.formula) << ";\n";
  rgb("surface", s.shading.front.color);
  rgb("inside", s.shading.back.color);
  rgb("background", glm::dvec3(s.shading.background));
  o << "origin_x = " << exactDecimal(-c.target.x) << ";\norigin_y = " << exactDecimal(-c.target.y)
    << ";\norigin_z = " << exactDecimal(-c.target.z) << ";\n"
    << "rot_x = " << exactDecimal(alpha) << ";\nrot_y = " << exactDecimal(-beta) << ";\nrot_z = " << exactDecimal(gamma)
    << ";\nscale_x = " << exactDecimal(scale) << ";\nscale_y = " << exactDecimal(scale) << ";\nscale_z = "
    << exactDecimal(scale) << ";\n";
  if (central) o << "perspective = central;\nspec_z = " << exactDecimal(distance / scale) << ";\n";
  // surf-alggeo knows its ball as "sphere" (a script saying "ball" saves nothing).
  const char* shape = s.clip.shape == ClipShape::Sphere ? "sphere" : s.clip.shape == ClipShape::Box ? "cube" : "none";
  const double radius = (s.clip.shape == ClipShape::Box ? s.clip.halfExtent.x : s.clip.radius) / scale;
  o << "clip = " << shape << ";\nradius = " << exactDecimal(radius) << ";\n"
    << "center_x = " << exactDecimal(center.x) << ";\ncenter_y = " << exactDecimal(center.y)
    << ";\ncenter_z = " << exactDecimal(center.z) << ";\n"
    << "clear_screen;\ndraw_surface;\n"
    << "filename = \"" << image << "\";\ncolor_file_format = ppm;\nsave_color_image;\n";
  return o.str();
}

// POV-Ray: poly { d, <coefficients> } in POV-Ray's term order (x exponent from d down, then y,
// then z), clipped by the clip sphere; orthographic camera framing it.
std::string povrayScene(const Scene& s, const CompiledScene& c) {
  const expr::ExpansionResult ex = expr::expandDegree(c.bound.folded);
  if (!ex.complete) throw UserError{kExitBadInput, "the formula is too large to expand into POV-Ray's poly form"};
  const int d = c.bound.degree;
  if (d > 35)
    throw UserError{kExitBadInput,
                    "POV-Ray's poly object stops at degree 35; this surface has degree " + std::to_string(d)};
  std::ostringstream coeffs;
  bool first = true;
  for (int i = d; i >= 0; --i)
    for (int j = d - i; j >= 0; --j)
      for (int k = d - i - j; k >= 0; --k) {
        const auto it = ex.terms.find(expr::monomialKey(i, j, k));
        coeffs << (first ? "" : ",") << exactDecimal(it == ex.terms.end() ? 0.0 : it->second.coefficient);
        first = false;
      }
  const double r = s.clip.boundingRadius();
  std::ostringstream o;
  o << "// " << (s.title.empty() ? s.name : s.title) << ", written by surfcast export\n"
    << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
    << "camera { orthographic location <0, 0, " << exactDecimal(3 * r) << "> look_at <0, 0, 0> right <" << exactDecimal(2 * r)
    << ", 0, 0> up <0, " << exactDecimal(2 * r) << ", 0> }\n"
    << "light_source { <" << exactDecimal(-4 * r) << ", " << exactDecimal(6 * r) << ", " << exactDecimal(10 * r) << "> color rgb 1 }\n"
    << "background { color rgb <0.13, 0.13, 0.15> }\n"
    << "poly { " << d << ", <" << coeffs.str() << "> sturm\n"
    << "  clipped_by { sphere { <0, 0, 0>, " << exactDecimal(r) << " } }\n"
    << "  pigment { color rgb <0.95, 0.62, 0.18> } finish { phong 0.4 }\n}\n";
  return o.str();
}

class ExportCommand : public Command {
public:
  explicit ExportCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("export", "Write a scene as a SURFER/jsurf file, a surf script or a POV-Ray scene");
    m_scene.addTo(*m_sub);
    m_sub->add_option("--format", m_format, "jsurf (SURFER), surf or povray (bench/peers)")
        ->check(CLI::IsMember({"jsurf", "surf", "povray"}))
        ->required();
    m_sub->add_option("--image", m_image, "surf: the image file its script saves")->capture_default_str();
    m_sub->add_option("-o,--output", m_output, "Output file (default: standard output)");
  }

  int run() override {
    const Scene scene = m_scene.resolve();
    int width = 0, height = 0;
    m_scene.imageSize(width, height);
    // A bad formula is refused in every format.
    const CompiledScene compiled = compileScene(scene, false, expr::kBatchExpansionBudget);
    // SURFER and jsurf draw one opaque surface; the surf and POV-Ray exports write one too.
    if (scene.layered())
      throw UserError{kExitBadInput, "export --format " + m_format + ": scene '" + scene.name + "' has " +
                                         std::to_string(scene.surfaceCount()) +
                                         " surface(s), translucent or several; the export writes one opaque "
                                         "surface: export a one-surface scene (or --formula)"};
    std::string text;
    if (m_format == "jsurf") {
      try {
        text = sceneToJsurf(scene);
      } catch (const std::invalid_argument& e) {
        throw UserError{kExitBadInput, std::string("export --format jsurf: ") + e.what()};
      }
    } else {
      text = m_format == "surf" ? surfScript(scene, width, height, m_image) : povrayScene(scene, compiled);
    }
    if (m_output.empty()) {
      std::cout << text;
      return kExitOk;
    }
    io::writeTextFile(m_output, text);
    return kExitOk;
  }

private:
  SceneOptions m_scene;
  std::string m_format;
  std::string m_image = "surf.ppm";
  std::string m_output;
};

} // namespace

std::unique_ptr<Command> makeExportCommand(CLI::App& parent) { return std::make_unique<ExportCommand>(parent); }

} // namespace sc::app
