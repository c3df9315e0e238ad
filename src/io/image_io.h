// Image files with string metadata: PNG (8-bit) through libpng, EXR (float), TIFF and JPEG through
// the OpenImageIO plugin (io/image_codec.h).
#pragma once

#include "core/image.h"
#include "io/atomic_file.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sc::io {

using Metadata = std::vector<std::pair<std::string, std::string>>;

// Whether an extension (".png", lower case) names a format writeImage writes.
bool knownImageExtension(const std::string& ext);

// Throws IoError when the folder is missing or the format unknown, before any
// rendering work is spent.
void checkWritable(const std::string& path);

// Writes to a temporary file beside path and renames it over path, so a failed or
// interrupted write never leaves a truncated image. Throws IoError.
// channelNames, when given, names every channel (RGBA then AOVs such as Z, P.x, N.x).
void writeImage(const std::string& path, const Image& image, const Metadata& metadata,
                const std::vector<std::string>& channelNames = {});

// Only the metadata of an image (no pixels decoded). Throws IoError.
Metadata readMetadata(const std::string& path);

// The 8-bit values a PNG of image holds: straight (not premultiplied) color, clamped to [0, 1],
// scaled to 255 and rounded (the Python package's arrays are these bytes).
std::vector<std::uint8_t> quantize8(const Image& image);

// Reads an image as float RGBA (for tests and comparisons). Throws IoError.
Image readImage(const std::string& path, Metadata* metadata = nullptr);

} // namespace sc::io
