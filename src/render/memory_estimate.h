// What a render will allocate, estimated before it allocates, so that a render too big for the
// machine is refused with the figure instead of ending in bad_alloc (or the OOM killer).
#pragma once

#include "render/render_types.h"

#include <cstddef>

namespace sc {

// Bytes a render of req allocates at its peak, image written: an upper estimate from a model
// measured on this project's renderers (docs/benchmarks.md, "Memory"), with N = width x height
// pixels and S = N x supersampling^2 samples:
//   base 64 MiB (GL driver, tape, G, programs),
//   CPU 20 B a pixel + 16 B a sample; GPU 24 B a pixel + 72 B a sample (its render targets),
//     and 8 B a sample per layer when it composites,
//   AOVs (surfaceBuffers): 56 B a pixel (depth, position, normal in double), 16 B per layer with
//     rootLayers, and 8 B a channel for the EXR's float image and the codec's copy of it.
// gpu: whether the GPU renderer may draw it (its targets are the larger).
std::size_t estimatedRenderBytes(const RenderRequest& req, bool gpu, int channels);

} // namespace sc
