#include "app/image_io.h"

#include "app/atomic_file.h"
#include "app/exit_codes.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <filesystem>

namespace sc::app {
namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr"; }

} // namespace

namespace {
void checkImageFormat(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff" && ext != ".jpg" && ext != ".jpeg")
    throw UserError{kExitIo, "output " + path + ": unknown image format '" + ext + "': use .png or .exr"};
}
} // namespace

void checkWritable(const std::string& path) {
  checkImageFormat(path);
  checkFolderWritable(path);
}

void writeImage(const std::string& path, const Image& image, const Metadata& metadata,
                const std::vector<std::string>& channelNames) {
  checkImageFormat(path); // the folder is checked by writeAtomically
  const std::string ext = lowerExtension(path);
  writeAtomically(path, [&](const std::string& temp) -> std::string {
    auto out = OIIO::ImageOutput::create(temp);
    if (!out) return "no image writer for '" + ext + "'";
    OIIO::ImageSpec spec(image.width, image.height, image.channels,
                         isFloatFormat(ext) ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (image.channels >= 4) spec.alpha_channel = 3;
    if (static_cast<int>(channelNames.size()) == image.channels) spec.channelnames = channelNames;
    spec.attribute("Software", "Surfcast");
    for (const auto& [key, value] : metadata) spec.attribute(key, value);
    if (out->open(temp, spec) && out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()) && out->close()) return {};
    const std::string why = out->geterror();
    return why.empty() ? "write failed" : why;
  });
}

namespace {
void appendMetadata(const OIIO::ImageSpec& spec, Metadata& metadata) {
  for (const auto& p : spec.extra_attribs) metadata.emplace_back(p.name().string(), p.get_string());
}
} // namespace

Metadata readMetadata(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw UserError{kExitIo, "cannot read image " + path + ": " + OIIO::geterror()};
  Metadata metadata;
  appendMetadata(in->spec(), metadata);
  in->close();
  return metadata;
}

Image readImage(const std::string& path, Metadata* metadata) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw UserError{kExitIo, "cannot read image " + path + ": " + OIIO::geterror()};
  const OIIO::ImageSpec& spec = in->spec();
  Image img(spec.width, spec.height, 4);
  std::vector<float> raw(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, raw.data()))
    throw UserError{kExitIo, "cannot read image " + path + ": " + in->geterror()};
  for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i)
    for (int c = 0; c < 4; ++c) {
      const int src = c < spec.nchannels ? c : (c == 3 ? -1 : spec.nchannels - 1);
      img.pixels[4 * i + static_cast<std::size_t>(c)] = src < 0 ? 1.0f : raw[i * static_cast<std::size_t>(spec.nchannels) + static_cast<std::size_t>(src)];
    }
  if (metadata) appendMetadata(spec, *metadata);
  in->close();
  return img;
}

} // namespace sc::app
