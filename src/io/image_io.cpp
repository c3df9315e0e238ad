#include "io/image_io.h"

#include "io/atomic_file.h"
#include "io/executable.h"
#include "io/image_codec.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace sc::io {
namespace fs = std::filesystem;

bool knownImageExtension(const std::string& ext) {
  for (const char* known : {".png", ".exr", ".tif", ".tiff", ".jpg", ".jpeg", ".ppm", ".ras"})
    if (ext == known) return true;
  return false;
}


namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// The format an output path is written in, by its extension; a stream without one (standard
// output, /dev/null, a pipe) gets PNG.
std::string outputExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext.empty() && checkOutputPath(path) == OutputKind::Stream ? ".png" : ext;
}

std::string checkImageFormat(const std::string& path) {
  const std::string ext = outputExtension(path);
  if (!knownImageExtension(ext))
    throw IoError("output " + path + ": unknown image format '" + ext + "': use .png or .exr");
  return ext;
}

// Where libsurfcast_oiio.so may be: $SURFCAST_PLUGIN_DIR (the tests, whose executables live in
// build/tests, set it), then beside the executable (a build tree), then ../lib/surfcast from
// bin/ (an install, SURFCAST_PLUGIN_RELDIR), found from the executable's own path so that an
// installed tree still works after it is moved.
std::vector<fs::path> pluginCandidates() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SURFCAST_PLUGIN_DIR"); env && *env) dirs.emplace_back(env);
  if (const fs::path bin = executableDirectory(); !bin.empty()) {
    dirs.push_back(bin);
    dirs.push_back((bin / SURFCAST_PLUGIN_RELDIR).lexically_normal());
  }
  std::vector<fs::path> files;
  for (const fs::path& d : dirs) files.push_back(d / "libsurfcast_oiio.so");
  return files;
}

const ImageCodec& codecFor(const std::string& path, const std::string& ext) {
  if (ext == ".png") return pngCodec();
  std::string why;
  const ImageCodec* codec = oiioCodec(why);
  if (!codec) throw IoError(path + ": " + why);
  return *codec;
}

} // namespace

const ImageCodec* oiioCodec(std::string& why) {
  static std::string failure;
  static const ImageCodec* const codec = []() -> const ImageCodec* {
    std::string tried;
    for (const fs::path& file : pluginCandidates()) {
      void* lib = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL); // kept loaded: its codec is static
      if (!lib) {
        if (fs::exists(file)) tried += std::string(tried.empty() ? "" : "; ") + dlerror();
        continue;
      }
      if (auto entry = reinterpret_cast<decltype(&surfcast_oiio_codec)>(dlsym(lib, "surfcast_oiio_codec")))
        return entry();
      tried += std::string(tried.empty() ? "" : "; ") + file.string() + " has no surfcast_oiio_codec";
    }
    failure = "formats other than PNG need the OpenImageIO plugin libsurfcast_oiio.so beside the surfcast executable "
              "or in ../lib/surfcast (" +
              (tried.empty() ? std::string("not found") : tried) +
              "): rebuild Surfcast, or set SURFCAST_PLUGIN_DIR, or write .png";
    return nullptr;
  }();
  if (!codec) why = failure;
  return codec;
}

namespace {

void putBigEndian(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xffu));
}

// Sun raster (.ras), surf's own default format (color_file_format = sun), which no library on
// the system writes: eight big-endian words (magic, width, height, depth 24, the data's length,
// type 1 "standard", no colour map), then rows of blue, green, red bytes, each padded to an
// even length. The colours as quantize8 gives them, over the background where translucent.
std::string writeSunRaster(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> bytes = quantize8(image);
  const std::size_t row = 3 * static_cast<std::size_t>(image.width), padded = row + (row & 1);
  std::string out;
  putBigEndian(out, 0x59a66a95u);
  putBigEndian(out, static_cast<std::uint32_t>(image.width));
  putBigEndian(out, static_cast<std::uint32_t>(image.height));
  putBigEndian(out, 24);
  putBigEndian(out, static_cast<std::uint32_t>(padded * static_cast<std::size_t>(image.height)));
  putBigEndian(out, 1);
  putBigEndian(out, 0);
  putBigEndian(out, 0);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = bytes.data() + (static_cast<std::size_t>(y) * image.width + x) * image.channels;
      const int g = image.channels >= 3 ? 1 : 0, b = image.channels >= 3 ? 2 : 0;
      out.push_back(static_cast<char>(p[b]));
      out.push_back(static_cast<char>(p[g]));
      out.push_back(static_cast<char>(p[0]));
    }
    if (padded != row) out.push_back('\0');
  }
  std::ofstream file(path, std::ios::binary);
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  return file ? std::string() : "cannot write the Sun raster file";
}

} // namespace

void checkWritable(const std::string& path) {
  checkOutputPath(path);
  const std::string ext = checkImageFormat(path);
  if (ext != ".ras") codecFor(path, ext); // a missing plugin is found before any rendering work is spent
}

void writeImage(const std::string& path, const Image& image, const Metadata& metadata,
                const std::vector<std::string>& channelNames) {
  const std::string ext = checkImageFormat(path); // the folder is checked by writeAtomically
  if (ext == ".ras") return writeAtomically(path, [&](const std::string& temp) { return writeSunRaster(temp, image); }, ext);
  const ImageCodec& codec = codecFor(path, ext);
  writeAtomically(
      path, [&](const std::string& temp) { return codec.write(temp, ext, image, metadata, channelNames); }, ext);
}

Metadata readMetadata(const std::string& path) {
  Metadata metadata;
  const std::string why = codecFor(path, lowerExtension(path)).read(path, nullptr, metadata);
  if (!why.empty()) throw IoError("cannot read image " + path + ": " + why);
  return metadata;
}

Image readImage(const std::string& path, Metadata* metadata) {
  Image image;
  Metadata m;
  const std::string why = codecFor(path, lowerExtension(path)).read(path, &image, m);
  if (!why.empty()) throw IoError("cannot read image " + path + ": " + why);
  if (metadata) *metadata = std::move(m);
  return image;
}

namespace {

std::uint8_t byteOf(float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

// One loop per channel count, branch-free: colour over alpha where 0 < alpha != 1, over 1
// (exact: x / 1 is x) elsewhere. Written so for a constant count it unrolls and vectorises (a
// loop over the count and a branch per value was a visible share of a render).
template <int kChannels> void quantizeRows(const float* in, std::uint8_t* out, std::size_t values) {
  for (std::size_t p = 0; p < values; p += kChannels) {
    const float alpha = kChannels == 4 ? in[p + 3] : 1.0f;
    const float over = kChannels == 4 && alpha > 0.0f && alpha != 1.0f ? alpha : 1.0f;
    for (int c = 0; c < kChannels; ++c) out[p + c] = byteOf(c == 3 ? in[p + c] : in[p + c] / over);
  }
}

} // namespace

std::vector<std::uint8_t> quantize8(const Image& image) {
  // In memory color is associated with alpha (premultiplied), in PNG it is not: divided by
  // alpha where alpha > 0, as OpenImageIO writes it. Then clamp, scale and round.
  std::vector<std::uint8_t> bytes(image.pixels.size());
  const float* in = image.pixels.data();
  switch (image.channels) {
  case 4: quantizeRows<4>(in, bytes.data(), bytes.size()); break;
  case 3: quantizeRows<3>(in, bytes.data(), bytes.size()); break;
  case 2: quantizeRows<2>(in, bytes.data(), bytes.size()); break;
  default: quantizeRows<1>(in, bytes.data(), bytes.size()); break;
  }
  return bytes;
}

} // namespace sc::io
