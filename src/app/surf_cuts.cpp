#include "app/surf_cuts.h"

#include "app/exit_codes.h"
#include "app/scene_options.h"
#include "core/expr/parser.h"
#include "core/frustum.h"
#include "core/expr/polynomial.h"
#include "core/shading.h"
#include "core/surf_tokens.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace sc::app {
namespace {

// The scene's surface k alone and opaque (the cut is drawn on it).
Scene surfaceAlone(const Scene& scene, int k) {
  Scene s = scene;
  if (k > 0) {
    const SceneSurface& surface = scene.moreSurfaces[static_cast<std::size_t>(k - 1)];
    s.formula = surface.formula;
    s.parameters = surface.parameters;
    s.shading.front = surface.front;
    s.shading.back = surface.back;
  }
  s.moreSurfaces.clear();
  s.opacity = 1.0;
  s.visible = true;
  return s;
}

// Hit buffers of scene at kCutSamples x the picture's size.
SurfaceBuffers sampled(const Scene& scene, const SurfImage& image, RenderSession& session) {
  const CompiledScene compiled = compileScene(scene, false, expr::kBatchExpansionBudget);
  RenderRequest request = sceneRequest(scene, compiled, kCutSamples * image.width, kCutSamples * image.height);
  request.surfaceBuffers = true;
  return session.render(request).surface;
}

// The camera's frame as the renderers shade with it (FrustumMap's axes and eye).
struct Frame {
  CameraFrame camera;
  bool perspective = false;
};

Frame frameOf(const SurfImage& image) {
  const FrustumMap map(*image.scene.camera, image.scene.clip, static_cast<double>(image.width) / image.height);
  return {{map.right(), map.up(), map.forward(), map.eye()}, image.scene.camera->projection == Projection::Perspective};
}

// The world size of a sample at depth d.
double footprint(const Camera& c, double depth, int samplesHigh) {
  const double view = c.projection == Projection::Perspective
                          ? 2.0 * depth * std::tan(0.5 * c.fovYDegrees * M_PI / 180.0)
                          : c.orthoHeight;
  return view / samplesHigh;
}

// What may hide a cut on surface k: the scene's surfaces that are not wholly transparent, and
// k itself (surf draws the cuts on an invisible surface as lines in space, steiner.pic's double
// lines). Empty where that is k alone (nothing else to hide it).
std::optional<Scene> occluders(const Scene& scene, int k) {
  Scene s = scene;
  s.moreSurfaces.clear();
  int count = 0;
  for (int i = 0; i < scene.surfaceCount(); ++i) {
    const bool first = i == 0;
    const double opacity = first ? scene.opacity : scene.moreSurfaces[static_cast<std::size_t>(i - 1)].opacity;
    if (i != k && !(opacity > 0.0)) continue;
    if (count++ == 0) {
      Scene alone = surfaceAlone(scene, i);
      alone.opacity = opacity;
      s.formula = alone.formula;
      s.shading.front = alone.shading.front;
      s.shading.back = alone.shading.back;
      s.opacity = alone.opacity;
      s.parameters = first ? scene.parameters : scene.moreSurfaces[static_cast<std::size_t>(i - 1)].parameters;
    } else {
      s.moreSurfaces.push_back(first ? SceneSurface{scene.formula, scene.parameters, scene.shading.front,
                                                    scene.shading.back, scene.opacity, true}
                                     : scene.moreSurfaces[static_cast<std::size_t>(i - 1)]);
    }
  }
  if (count <= 1) return std::nullopt;
  s.opacity = std::max(s.opacity, 1e-3); // drawn, so that its crossings count
  return s;
}

// The cut g and its gradient, compiled.
struct CutPolynomial {
  expr::BoundFormula g;
  expr::Tree dg[3]; // monomials (derivativeText): numbers, x, y, z, + * ^ only
};

// Half of a cut's width in the scene's units: surf's curve_width 20 / 273, a half of it.
double halfWidth(const SurfCut& cut) { return 0.5 * cut.width * 20.0 / 273.0; }

class CutInk {
public:
  CutInk(const SurfImage& image, const SurfCut& cut, Image& out)
      : m_image(image), m_cut(cut), m_out(out), m_frame(frameOf(image)),
        m_coverage(static_cast<std::size_t>(out.width) * out.height, 0.0),
        m_color(static_cast<std::size_t>(out.width) * out.height, glm::dvec3(0.0)) {
    m_material = cut.surface == 0 ? image.scene.shading.front
                                  : image.scene.moreSurfaces[static_cast<std::size_t>(cut.surface - 1)].front;
    m_material.color = cut.color;
  }

  // Sample k of `on` (the cut surface alone): ink where its point is within half the width of
  // the cut and it is the scene's first hit there (all: the whole scene, where it has more
  // than one surface).
  void sample(const SurfaceBuffers& on, const SurfaceBuffers* all, const CutPolynomial& cut, std::size_t k) {
    if (std::isnan(on.depth[k])) return;
    // Hidden where a surface that is not wholly transparent lies in front by more than the two
    // renders' roots may differ (a hundredth of a sample, as the roots are pinned to 1e-3 px).
    if (all && all->depth[k] < on.depth[k] - 0.01 * footprint(*m_image.scene.camera, on.depth[k], on.height)) return;
    const glm::dvec3 p(on.position[3 * k], on.position[3 * k + 1], on.position[3 * k + 2]);
    const double g = expr::evaluateTree(cut.g.folded, p.x, p.y, p.z);
    glm::dvec3 grad;
    for (int a = 0; a < 3; ++a) grad[a] = expr::evaluateTree(cut.dg[a], p.x, p.y, p.z);
    if (!(std::fabs(g) <= halfWidth(m_cut) * glm::length(grad))) return;
    const glm::dvec3 n(on.normal[3 * k], on.normal[3 * k + 1], on.normal[3 * k + 2]);
    const glm::dvec3 toEye = m_frame.perspective ? glm::normalize(m_frame.camera.eye - p) : -m_frame.camera.forward;
    ShadingModel model = m_image.scene.shading;
    model.front = model.back = m_material;
    const std::size_t px = (k % static_cast<std::size_t>(on.width)) / kCutSamples;
    const std::size_t py = (k / static_cast<std::size_t>(on.width)) / kCutSamples;
    const std::size_t i = py * static_cast<std::size_t>(m_out.width) + px;
    m_coverage[i] += 1.0 / (kCutSamples * kCutSamples);
    m_color[i] += shadeHit(model, m_frame.camera, n, toEye, p) / double(kCutSamples * kCutSamples);
  }

  // Each pixel: its colour and the ink in the share of its samples that are ink.
  long long finish() {
    long long inked = 0;
    for (std::size_t i = 0; i < m_coverage.size(); ++i) {
      if (m_coverage[i] <= 0.0) continue;
      float* px = m_out.pixels.data() + 4 * i;
      for (int a = 0; a < 3; ++a)
        px[a] = static_cast<float>((1.0 - m_coverage[i]) * px[a] + m_color[i][a]);
      ++inked;
    }
    return inked;
  }

private:
  const SurfImage& m_image;
  const SurfCut& m_cut;
  Image& m_out;
  Frame m_frame;
  Material m_material;
  std::vector<double> m_coverage;    // a pixel's ink samples' share
  std::vector<glm::dvec3> m_color;   // their shaded colours, summed in shares
};

CutPolynomial compiledCut(const SurfImage& image, const SurfCut& cut) {
  CutPolynomial c;
  try {
    c.g = expr::compileFormula(cut.formula, {}, expr::kBatchExpansionBudget);
    for (int a = 0; a < 3; ++a) {
      const std::string d = derivativeText(cut.formula, a);
      c.dg[a] = expr::parse(d);
    }
  } catch (const std::exception& e) {
    throw UserError{kExitBadInput, image.scene.source + ":" + std::to_string(cut.line) + ": the cut: " + e.what()};
  }
  return c;
}

} // namespace

long long drawSurfCuts(const SurfImage& image, Image& out, RenderSession& session) {
  if (image.cuts.empty() || !image.scene.camera) return 0;
  // Each surface's buffers, and those of what may hide it, rendered once for all its cuts
  // (sextic_planes.pic draws nine cuts on one surface).
  std::map<int, SurfaceBuffers> on;
  std::map<int, std::optional<SurfaceBuffers>> hiders;
  long long inked = 0;
  for (const SurfCut& cut : image.cuts) {
    const CutPolynomial polynomial = compiledCut(image, cut);
    if (!on.count(cut.surface)) {
      on[cut.surface] = sampled(surfaceAlone(image.scene, cut.surface), image, session);
      std::optional<SurfaceBuffers>& all = hiders[cut.surface];
      if (const std::optional<Scene> front = occluders(image.scene, cut.surface)) all = sampled(*front, image, session);
    }
    const SurfaceBuffers& buffers = on[cut.surface];
    const std::optional<SurfaceBuffers>& all = hiders[cut.surface];
    CutInk ink(image, cut, out);
    for (std::size_t k = 0; k < buffers.depth.size(); ++k) ink.sample(buffers, all ? &*all : nullptr, polynomial, k);
    inked += ink.finish();
  }
  return inked;
}

} // namespace sc::app
