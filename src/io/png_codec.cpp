// PNG through libpng: 8-bit RGBA (or RGB, gray) out, any PNG in as float RGBA, with the
// metadata as text chunks, written and read as OpenImageIO does (so images written before the
// codec split, and the golden references, read the same; tests/image_codec_test.cpp checks it
// against the plugin): one tEXt chunk per key, iTXt when the value is not ASCII,
// "ImageDescription" as the standard keyword "Description", color associated with alpha in
// memory and not in the file.
// libpng reports errors by longjmp, so the functions that call it (encode, decode) hold only
// plain pointers and values.
#include "io/image_codec.h"
#include "io/image_io.h"
#include "io/png_idat.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <thread>

namespace sc::io {
namespace {

// The "up" filter on every row (io/png_idat.h), and zlib's level by size: libpng's defaults (level
// 6, the filter chosen per row) took a third of a whole `surfcast render` process at 512x512.
// From 512x512 up, where the deflate is a tenth of the process, level 1 (level 3 is a third
// slower for files a tenth smaller); below, where it costs little, level 3's smaller files.
int compressionLevel(int width, int height) { return static_cast<long long>(width) * height >= 512 * 512 ? 1 : 3; }

const char* pngKey(const std::string& key) { return key == "ImageDescription" ? "Description" : key.c_str(); }
std::string metadataKey(const char* key) { return std::strcmp(key, "Description") == 0 ? "ImageDescription" : key; }

bool isAscii(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

struct File {
  std::FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};

void onError(png_structp png, png_const_charp message) {
  auto* why = static_cast<std::string*>(png_get_error_ptr(png));
  *why = message;
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

// Deflate threads for an image: from 512x512 up, where deflating is a tenth of the process
// (io/png_idat.h), as many as there are cores, at most 4; one below.
int deflateParts(int width, int height) {
  if (static_cast<long long>(width) * height < 512 * 512) return 1;
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u));
}

// imageData: the IDAT chunk's zlib stream (io/png_idat.h); libpng writes the header and the
// text chunks. Returns false on a libpng error.
bool encode(std::FILE* f, int width, int height, int colorType, const std::vector<std::uint8_t>& imageData,
            png_text* text, int texts, std::string* why) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, why, onError, onWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, colorType,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (texts > 0) png_set_text(png, info, text, texts);
  png_write_info(png, info);
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), imageData.data(), imageData.size());
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
  png_destroy_write_struct(&png, &info);
  return true;
}

std::string writePng(const std::string& path, const std::string&, const Image& image, const Metadata& metadata,
                     const std::vector<std::string>&) {
  static const int kColorType[] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                   PNG_COLOR_TYPE_RGBA};
  if (image.channels < 1 || image.channels > 4)
    return "PNG holds 1 to 4 channels, not " + std::to_string(image.channels);
  const std::vector<std::uint8_t> imageData =
      pngImageData(quantize8(image).data(), image.width, image.height, image.channels,
                   compressionLevel(image.width, image.height), deflateParts(image.width, image.height));
  Metadata all{{"Software", "Surfcast"}};
  all.insert(all.end(), metadata.begin(), metadata.end());
  std::vector<png_text> text(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool ascii = isAscii(all[i].second);
    text[i].compression = ascii ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    text[i].key = const_cast<png_charp>(pngKey(all[i].first));
    text[i].text = const_cast<png_charp>(all[i].second.c_str());
    (ascii ? text[i].text_length : text[i].itxt_length) = all[i].second.size();
  }
  File file{std::fopen(path.c_str(), "wb")};
  if (!file.f) return std::strerror(errno);
  std::string why;
  if (!encode(file.f, image.width, image.height, kColorType[image.channels], imageData, text.data(),
              static_cast<int>(text.size()), &why))
    return why.empty() ? "libpng could not write the image" : why;
  if (std::fclose(std::exchange(file.f, nullptr)) != 0) return std::strerror(errno);
  return {};
}

// Reads the header and text; with rgba, also the pixels as 8- or 16-bit RGBA (16-bit
// big-endian as libpng gives it). Returns false on a libpng error. Every object with a destructor
// lives in the caller's frame, so a longjmp out of libpng skips none.
bool decode(std::FILE* f, Metadata* metadata, std::vector<png_byte>* rgba, std::vector<png_bytep>* rows, int* width,
            int* height, int* depth, std::string* why) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, why, onError, onWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  png_textp text = nullptr;
  const int texts = png_get_text(png, info, &text, nullptr);
  for (int i = 0; i < texts; ++i) {
    const bool international = text[i].compression >= PNG_ITXT_COMPRESSION_NONE; // iTXt: UTF-8
    metadata->emplace_back(metadataKey(text[i].key),
                           std::string(text[i].text, international ? text[i].itxt_length : text[i].text_length));
  }
  if (rgba) {
    // Every color type to RGBA: palette and low bit depths expanded, gray to RGB, opaque alpha.
    png_set_expand(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xffff, PNG_FILLER_AFTER);
    png_read_update_info(png, info);
    *depth = png_get_bit_depth(png, info);
    const std::size_t rowBytes = png_get_rowbytes(png, info);
    rgba->resize(rowBytes * static_cast<std::size_t>(*height));
    rows->resize(static_cast<std::size_t>(*height));
    for (int y = 0; y < *height; ++y)
      (*rows)[static_cast<std::size_t>(y)] = rgba->data() + rowBytes * static_cast<std::size_t>(y);
    png_read_image(png, rows->data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

std::string readPng(const std::string& path, Image* pixels, Metadata& metadata) {
  File file{std::fopen(path.c_str(), "rb")};
  if (!file.f) return std::strerror(errno);
  png_byte signature[8] = {};
  if (std::fread(signature, 1, 8, file.f) != 8 || png_sig_cmp(signature, 0, 8) != 0) return "not a PNG file";
  std::rewind(file.f);
  std::vector<png_byte> rgba;
  std::vector<png_bytep> rows;
  int width = 0, height = 0, depth = 8;
  std::string why;
  if (!decode(file.f, &metadata, pixels ? &rgba : nullptr, &rows, &width, &height, &depth, &why))
    return why.empty() ? "libpng could not read the image" : why;
  if (!pixels) return {};
  *pixels = Image(width, height, 4);
  // Color associated with alpha (see writePng) in integers, truncated, then times the
  // reciprocal of the largest value: as OpenImageIO reads PNG, to the same floats.
  const unsigned top = depth == 16 ? 65535u : 255u;
  const auto sample = [&](std::size_t i) -> unsigned {
    return depth == 16 ? unsigned(rgba[2 * i] << 8 | rgba[2 * i + 1]) : rgba[i];
  };
  std::vector<float>& p = pixels->pixels;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const unsigned alpha = sample(i - i % 4 + 3);
    const unsigned v = i % 4 == 3 ? alpha : sample(i) * alpha / top;
    p[i] = static_cast<float>(v) * (1.0f / static_cast<float>(top));
  }
  return {};
}

} // namespace

const ImageCodec& pngCodec() {
  static const ImageCodec codec{writePng, readPng};
  return codec;
}

} // namespace sc::io
