// surf's dithering (dither_surface, dither_curve, save_dithered_image: core/surf_script.h): a
// colour picture turned into black and white ink for a printer, as surf's dither window does.
// GL-free. The error diffusions (Floyd-Steinberg, Jarvis-Judice-Ninke, Stucki) on a serpentine
// raster or not, and the ordered dithers (dispersed dot: Bayer matrices of 4, 8 or 16; clustered
// dot: a 4x4 cluster). surf's random weights and edge enhancement are not copied: the same
// picture always gives the same dots.
#pragma once

#include "core/image.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sc {

struct DitherOptions {
  int method = 1;          // surf's dithering_method: 0 Floyd-Steinberg, 1 Jarvis-Judice-Ninke, 2 Stucki,
                           // 3 clustered dot, 4 dispersed dot (5, 6 dot diffusion: refused)
  bool serpentine = true;  // serpentine_raster
  int patternSize = 1;     // pattern_size: 0 4x4, 1 8x8, 2 16x16 (dispersed dot)
  double gamma = 1.3;      // tone_scale_adjustment's gamma (1: none)
  int dotsPerInch = 300;   // resolution, for PostScript's size on paper
  // surf's `background`: the intensity the picture's background pixels (those of colour
  // backgroundColor, the scene's) take, 1 white paper; negative: dithered as they are.
  double background = 1.0;
  float backgroundColor[3] = {-1.0f, -1.0f, -1.0f};
};

// One byte a pixel, row-major from the top: 1 white (paper), 0 black (ink).
struct Bilevel {
  int width = 0, height = 0;
  std::vector<std::uint8_t> white;
};

// The picture's luminance (Rec. 601 weights), tone-scaled by gamma, its background at
// `background`, dithered. Throws
// std::invalid_argument for a method Surfcast does not have.
Bilevel dither(const Image& picture, const DitherOptions& options);

} // namespace sc
