// Black-and-white pictures (core/dither.h) as surf's save_dithered_image writes them: PBM, PGM,
// X bitmap, PostScript and encapsulated PostScript (written here: a few lines each), and PNG
// or TIFF through io/image_io.h.
#pragma once

#include "core/dither.h"

#include <string>

namespace sc::io {

// Writes to path atomically, in the format its extension names (.pbm .pgm .xbm .ps .eps .png
// .tif .tiff), else in `format` (surf's dithered_file_format: postscript, encapsulated, xbm,
// tiff, pgm, pbm). dotsPerInch sizes PostScript on paper. Throws IoError for another format.
void writeBilevel(const std::string& path, const std::string& format, const Bilevel& picture, int dotsPerInch);

} // namespace sc::io
