// Where a surf script's picture goes (surfcast surf, app/surf_command.cpp): a file in the format
// its name says, else in the script's color_file_format (surf's chmutov_pn_16.pic saves
// NAME.xxx as a ppm); "| COMMAND" (with --allow-pipe) runs COMMAND with the picture on its
// standard input; a dithered picture (save_dithered_image) as black and white
// (io/bilevel_io.h).
#pragma once

#include "core/image.h"
#include "core/surf_script.h"
#include "io/image_io.h"

namespace sc::app {

// Throws UserError (2 bad input, 3 I/O: a command that fails, a file that cannot be written).
void writeSurfPicture(const SurfImage& image, const Image& picture, const io::Metadata& metadata);

} // namespace sc::app
