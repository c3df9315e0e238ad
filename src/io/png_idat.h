// The PNG image data (the zlib stream of the IDAT chunks) of 8-bit rows with the "up" filter,
// deflated in parts on as many threads.
//
// Why: deflating a 512x512 render on one core, after both cores have traced the rays, is a
// tenth of a whole `surfcast render` process. Each part is deflated on its
// own (raw deflate, a sync flush at its end so the next starts on a byte); the parts
// concatenate into one valid stream behind the zlib header, with the parts' Adler-32 sums
// combined (zlib's adler32_combine). The cost: each part starts with an empty dictionary (a few
// hundred bytes more). What pigz does for gzip.
#pragma once

#include <cstdint>
#include <vector>

namespace sc::io {

// rows: height rows of width * channels bytes, top first. parts >= 1.
std::vector<std::uint8_t> pngImageData(const std::uint8_t* rows, int width, int height, int channels, int level,
                                       int parts);

} // namespace sc::io
