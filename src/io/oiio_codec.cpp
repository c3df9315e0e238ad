// The OpenImageIO plugin (libsurfcast_oiio.so): every image format but PNG, loaded by
// app/image_io.cpp on first use (why a plugin: io/image_codec.h).
#include "io/image_codec.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>

namespace sc::io {
namespace {

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr"; }

std::string writeOiio(const std::string& path, const std::string& ext, const Image& image, const Metadata& metadata,
                      const std::vector<std::string>& channelNames) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return "no image writer for '" + ext + "'";
  // A format without alpha (PPM: surf's scripts save it) gets the colour alone, the pixels read
  // with RGBA's stride.
  const int channels = image.channels == 4 && !out->supports("alpha") ? 3 : image.channels;
  OIIO::ImageSpec spec(image.width, image.height, channels,
                       isFloatFormat(ext) ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (channels >= 4) spec.alpha_channel = 3;
  if (static_cast<int>(channelNames.size()) == channels) spec.channelnames = channelNames;
  spec.attribute("Software", "Surfcast");
  for (const auto& [key, value] : metadata) spec.attribute(key, value);
  const OIIO::stride_t xstride = static_cast<OIIO::stride_t>(image.channels * sizeof(float));
  if (out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data(), xstride) && out->close())
    return {};
  const std::string why = out->geterror();
  return why.empty() ? "write failed" : why;
}

std::string readOiio(const std::string& path, Image* pixels, Metadata& metadata) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  for (const auto& p : spec.extra_attribs) metadata.emplace_back(p.name().string(), p.get_string());
  if (!pixels) return {};
  *pixels = Image(spec.width, spec.height, 4);
  std::vector<float> raw(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, raw.data())) return in->geterror();
  const std::size_t channels = static_cast<std::size_t>(spec.nchannels);
  for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i)
    for (std::size_t c = 0; c < 4; ++c) {
      // Gray and RGB to RGBA: the last channel repeated, alpha 1.
      const std::size_t src = std::min(c, channels - 1);
      pixels->pixels[4 * i + c] = c == 3 && channels < 4 ? 1.0f : raw[i * channels + src];
    }
  return {};
}

} // namespace
} // namespace sc::io

extern "C" const sc::io::ImageCodec* surfcast_oiio_codec() {
  static const sc::io::ImageCodec codec{sc::io::writeOiio, sc::io::readOiio};
  return &codec;
}
