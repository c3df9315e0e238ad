#include "render/render_types.h"

#include "core/scene.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sc {

// Box filter of an s x s supersampled image.
namespace {

// G of formula on map into form, its timings added to stats.
void computeForm(const RenderRequest& req, const expr::Tape& formula, const FrustumMap& map, FrustumForm& form,
                 RenderStats& stats, bool extended) {
  form.compute(formula, map, req.degree, extended);
  stats.sampleSeconds += form.timing().sampleSeconds;
  stats.coefficientSeconds += form.timing().coefficientSeconds;
  stats.estimatedRelativeError = std::max(stats.estimatedRelativeError, form.estimatedRelativeError());
}

FrustumMap requestMap(const RenderRequest& req) {
  const ImageView view = imageView(req.camera, req.width, req.height); // the camera's pixel grid
  return FrustumMap(view.camera, req.clip, view.aspect);
}

} // namespace

FrustumMap runCpuStage(const RenderRequest& req, FrustumForm& form, RenderStats& stats, bool extended) {
  const FrustumMap map = requestMap(req);
  computeForm(req, *req.formula, map, form, stats, extended);
  return map;
}

FrustumMap runCpuStages(const RenderRequest& req, std::vector<FrustumForm>& forms, RenderStats& stats, bool extended) {
  forms.resize(req.surfaces.size());
  const FrustumMap map = requestMap(req);
  for (std::size_t s = 0; s < req.surfaces.size(); ++s)
    computeForm(req, *req.surfaces[s].formula, map, forms[s], stats, extended);
  return map;
}

Image downsampleBox(const Image& big, int s) {
  Image out(big.width / s, big.height / s);
  const float norm = 1.0f / static_cast<float>(s * s);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      float* o = out.at(x, y);
      for (int dy = 0; dy < s; ++dy)
        for (int dx = 0; dx < s; ++dx) {
          const float* i = big.at(x * s + dx, y * s + dy);
          for (int c = 0; c < 4; ++c) o[c] += i[c] * norm;
        }
    }
  return out;
}

void checkRenderRequest(const RenderRequest& r) {
  if (!r.formula) throw std::invalid_argument("no formula to render");
  if (r.surfaces.size() > static_cast<std::size_t>(kMaxSurfaces))
    throw std::invalid_argument("at most " + std::to_string(kMaxSurfaces) + " surfaces in a scene");
  for (const RenderSurface& s : r.surfaces) {
    if (!s.formula) throw std::invalid_argument("a surface without a formula");
    if (!(s.opacity >= 0.0 && s.opacity <= 1.0)) throw std::invalid_argument("opacity must be in 0..1");
  }
  if (r.layers < 1 || r.layers > kMaxLayers)
    throw std::invalid_argument("layers must be 1.." + std::to_string(kMaxLayers));
  if (r.width < 1 || r.height < 1 || r.width > kMaxImageSide || r.height > kMaxImageSide)
    throw std::invalid_argument("image size " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                                " out of range: each side must be 1.." + std::to_string(kMaxImageSide));
  if (r.supersampling < 1 || r.supersampling > 8)
    throw std::invalid_argument("anti-aliasing must be 1..8 samples per axis");
  const long long samples = static_cast<long long>(r.width) * r.height * r.supersampling * r.supersampling;
  if (samples > kMaxImagePixels)
    throw std::invalid_argument("image too large: " + std::to_string(samples) + " samples, limit " +
                                std::to_string(kMaxImagePixels));
}

} // namespace sc
