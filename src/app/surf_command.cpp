// surfcast surf SCRIPT...: surf's scripts (core/surf_script.h), each image they save rendered by
// Surfcast and written where the script says. What Singular's plot() runs as `surf FILE`
// (lib/surfcast/compat/surf), so it draws with Surfcast where surf is not installed.
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/render_session.h"
#include "app/scene_options.h"
#include "app/surf_cuts.h"
#include "app/surf_output.h"
#include "core/expr/polynomial.h"
#include "core/plane_curve.h"
#include "core/surf_script.h"
#include "io/image_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace sc::app {
namespace {

std::string readScript(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError{kExitIo, path + ": cannot read the surf script (does it exist?)"};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where a script that saves nothing puts its picture: SCRIPT.png in the current folder (the
// script's file name without its folder and extension).
std::string unsavedName(const std::string& path) {
  const std::filesystem::path stem = std::filesystem::path(path).stem();
  return (stem.empty() ? std::string("surf") : stem.string()) + ".png";
}

// surf's curve_width in pixels: surf draws a line curve_width min(width, height) / 273 pixels
// thick (its red summed across a circle's line, curve_width 1 to 8 at 200 to 800 pixels: within
// 2% of that), a width in the view rather than in pixels.
double curveWidthInPixels(const SurfImage& image) {
  return image.curveWidth * std::min(image.width, image.height) / 273.0;
}

class SurfCommand : public Command {
public:
  explicit SurfCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("surf", "Run surf scripts (surf 1.0's language, as Singular's plot() writes them) "
                                          "and render the images they save");
    m_sub->add_option("scripts", m_scripts, "surf script files, run in order")->required();
    m_choice.renderer = defaultRenderer();
    m_sub->add_option("--renderer", m_choice.renderer, "Renderer: auto, gpu or cpu (as surfcast render)")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
    m_sub->add_flag("-v,--verbose", m_verbose, "Print each image written and how it was rendered");
    m_sub->add_flag("-n,--dry-run", m_dryRun,
                    "Run the scripts and list the pictures they would save (file, size, what), drawing none");
    m_sub->add_flag("--allow-pipe", m_allowPipe,
                    "Let a script's filename = \"| COMMAND\" run COMMAND (sh -c) with the image on its standard "
                    "input, as surf does; refused without it");
  }

  int run() override {
    // Every script is read and run first: a bad one stops the command before any image is drawn.
    std::vector<SurfImage> images;
    for (const std::string& path : m_scripts) {
      try {
        std::vector<SurfImage> more = runSurfScript(readScript(path), path, unsavedName(path), m_allowPipe);
        for (SurfImage& image : more) images.push_back(std::move(image));
      } catch (const SurfScriptError& e) {
        throw UserError{kExitBadInput, e.headline() + " (surfcast surf: surf's language, docs/usage.md)" + e.caret()};
      }
    }
    if (images.empty()) std::fprintf(stderr, "surfcast: warning: the scripts draw no surface (no draw_surface)\n");
    if (m_dryRun) {
      for (const SurfImage& image : images)
        std::printf("%s %dx%d %s (line %d of %s)\n", image.filename.c_str(), image.width, image.height,
                    !image.curveFormula.empty() ? "curve" : image.dithered ? "dithered surface" : "surface", image.line,
                    image.scene.source.c_str());
      return kExitOk;
    }
    m_choice.frames = static_cast<int>(images.size());
    std::optional<RenderSession> session;
    for (const SurfImage& image : images) {
      const std::string where = image.scene.source + ":" + std::to_string(image.line) + ": ";
      if (!image.curveFormula.empty()) {
        writeCurve(image, where);
        std::cout << image.filename << "\n";
        continue;
      }
      const CompiledScene compiled = [&] {
        try {
          return compileScene(image.scene, false, expr::kBatchExpansionBudget);
        } catch (const UserError& e) {
          throw UserError{e.code, where + e.message};
        }
      }();
      if (!session) session.emplace(m_choice);
      if (image.stereo)
        std::fprintf(stderr, "surfcast: %sstereo_eye: drawn for one eye, not as surf's red-green stereo pair\n",
                     where.c_str());
      RenderRequest request = sceneRequest(image.scene, compiled, image.width, image.height);
      request.supersampling = image.antialiasing;
      RenderResult result = session->render(request);
      if (!image.cuts.empty()) {
        drawSurfCuts(image, result.color, *session);
        std::fprintf(stderr,
                     "surfcast: %s%zu cut%s drawn from the surface's points a third of a pixel apart (not certified: a "
                     "piece of a cut shorter than that may be missing)\n",
                     where.c_str(), image.cuts.size(), image.cuts.size() == 1 ? "" : "s");
      }
      writeSurfPicture(image, result.color,
                     renderMetadata(image.scene, compiled.degree, image.width, image.height, image.antialiasing,
                                    session->used()));
      std::cout << image.filename << "\n";
      if (m_verbose)
        std::fprintf(stderr, "surfcast: %s (line %d of %s): %dx%d, degree %d, %s\n", image.filename.c_str(), image.line,
                     image.scene.source.c_str(), image.width, image.height, compiled.degree,
                     session->description().c_str());
    }
    return kExitOk;
  }

private:
  // A plane curve's picture (core/plane_curve.h): ink on the background, its undecided pixels
  // counted on stderr.
  void writeCurve(const SurfImage& image, const std::string& where) const {
    expr::BoundFormula curve;
    try {
      curve = expr::compileFormula(image.curveFormula, {}, expr::kBatchExpansionBudget);
    } catch (const expr::FormulaError& e) {
      throw UserError{kExitBadInput, where + "the curve: " + e.what()};
    }
    const double unit = 20.0 / std::min(image.width, image.height);
    const PlaneView view{-0.5 * image.width * unit, 0.5 * image.height * unit, unit};
    CurveRaster raster;
    try {
      raster = rasterizePlaneCurve(curve.folded, view, image.width, image.height, curveWidthInPixels(image));
    } catch (const std::invalid_argument& e) {
      throw UserError{kExitBadInput, where + e.what()};
    }
    Image out(image.width, image.height);
    const glm::dvec4 bg = image.scene.shading.background;
    for (std::size_t i = 0; i < raster.ink.size(); ++i) {
      const glm::dvec3 c = raster.ink[i] ? image.curveColor : glm::dvec3(bg);
      float* px = out.pixels.data() + 4 * i;
      px[0] = static_cast<float>(c.r);
      px[1] = static_cast<float>(c.g);
      px[2] = static_cast<float>(c.b);
      px[3] = 1.0f;
    }
    writeSurfPicture(image, out, {{"surfcast:curve", image.curveFormula}});
    if (raster.undecided > 0)
      std::fprintf(stderr,
                   "surfcast: %s%lld pixels of the curve undecided (drawn as ink: the curve passes within its "
                   "rounding there, e.g. a touching or isolated point)\n",
                   where.c_str(), raster.undecided);
    if (m_verbose)
      std::fprintf(stderr, "surfcast: %s (line %d of %s): %dx%d, a curve of degree %d\n", image.filename.c_str(),
                   image.line, image.scene.source.c_str(), image.width, image.height, curve.degree);
  }

  std::vector<std::string> m_scripts;
  RendererChoice m_choice;
  bool m_verbose = false;
  bool m_allowPipe = false;
  bool m_dryRun = false;
};

} // namespace

std::unique_ptr<Command> makeSurfCommand(CLI::App& parent) { return std::make_unique<SurfCommand>(parent); }

} // namespace sc::app
