#include "render/memory_estimate.h"

namespace sc {

std::size_t estimatedRenderBytes(const RenderRequest& req, bool gpu, int channels) {
  const double pixels = static_cast<double>(req.width) * req.height;
  const double samples = pixels * req.supersampling * req.supersampling;
  const double layers = req.compositing() ? req.layers : 0;
  double bytes = 64.0 * (1 << 20);
  bytes += gpu ? 24.0 * pixels + (72.0 + 8.0 * layers) * samples : 20.0 * pixels + 16.0 * samples;
  if (req.surfaceBuffers) bytes += pixels * (56.0 + (req.rootLayers ? 16.0 * req.layers : 0.0) + 8.0 * channels);
  return static_cast<std::size_t>(bytes);
}

} // namespace sc
