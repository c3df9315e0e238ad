// The two image codecs behind app/image_io.h: PNG through libpng, in the executable, and every
// other format (EXR, TIFF, JPEG) through OpenImageIO, in the plugin libsurfcast_oiio.so that is
// loaded on first use. Why a plugin: Debian's OpenImageIO pulls in ~260 libraries whose loading
// and relocation took longer, at every start of surfcast, than a 512x512 frame of Sarti's
// dodecic; PNG, the common case, needs only libpng.
// The functions report failures as a message (empty: success), never by exceptions, as they
// cross the dlopen boundary.
#pragma once

#include "core/image.h"

#include <string>
#include <utility>
#include <vector>

namespace sc::io {

using Metadata = std::vector<std::pair<std::string, std::string>>;

struct ImageCodec {
  // Writes image (float, 1-4 channels or more with channelNames) to path in the format of ext
  // (lower case, with the dot): 8-bit for PNG, TIFF, JPEG; float for EXR.
  std::string (*write)(const std::string& path, const std::string& ext, const Image& image, const Metadata& metadata,
                       const std::vector<std::string>& channelNames);
  // Reads the metadata and, when pixels is not null, the image as float RGBA.
  std::string (*read)(const std::string& path, Image* pixels, Metadata& metadata);
};

// libpng.
const ImageCodec& pngCodec();

// The OpenImageIO plugin, loaded on the first call; null with why when it cannot be loaded.
const ImageCodec* oiioCodec(std::string& why);

} // namespace sc::io

// The plugin's one entry point.
extern "C" const sc::io::ImageCodec* surfcast_oiio_codec();
