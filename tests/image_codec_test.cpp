// The two image codecs (io/image_codec.h): PNG through libpng in the executable, the rest
// through the OpenImageIO plugin. Each PNG read is checked against the other codec's read of
// the same file, so libpng and OpenImageIO must agree on pixels and metadata.
#include "io/image_codec.h"
#include "io/image_io.h"
#include "io/png_idat.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

namespace sc::io {
namespace {

namespace fs = std::filesystem;

std::string value(const Metadata& m, const std::string& key) {
  for (const auto& [k, v] : m)
    if (k == key) return v;
  return "<missing>";
}

Image gradient(int w, int h) {
  Image img(w, h, 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = img.at(x, y);
      p[0] = static_cast<float>(x) / static_cast<float>(w - 1);
      p[1] = static_cast<float>(y) / static_cast<float>(h - 1);
      p[2] = 0.5f * static_cast<float>((x + y) % 7) / 6.0f;
      p[3] = x < w / 2 ? 1.0f : 0.25f;
      if (p[3] < 1.0f) p[0] *= p[3], p[1] *= p[3], p[2] *= p[3]; // associated alpha
    }
  return img;
}

const ImageCodec& oiio() {
  std::string why;
  const ImageCodec* codec = oiioCodec(why);
  if (!codec) throw std::runtime_error(why);
  return *codec;
}

TEST(ImageCodecs, PngRoundTripKeepsPixelsAndMetadata) {
  const std::string path = (fs::temp_directory_path() / "surfcast-codec-test.png").string();
  const Image img = gradient(37, 21);
  const std::string scene =
      std::string("title = \"Endra\xc3\x9f octic\"\nformula = '") + std::string(3000, 'x') + "'\n";
  io::writeImage(path, img, {{"surfcast:scene", scene}, {"surfcast:degree", "8"}, {"ImageDescription", "a torus"}});
  Metadata m;
  const Image back = io::readImage(path, &m);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 21);
  // 8-bit steps; color is associated with alpha in memory, not in the file, so its error adds
  // alpha's rounding to its own.
  for (std::size_t i = 0; i < img.pixels.size(); ++i) ASSERT_NEAR(back.pixels[i], img.pixels[i], 1.0 / 255.0) << i;
  EXPECT_EQ(value(m, "surfcast:scene"), scene); // UTF-8 and 3 KB survive (iTXt)
  EXPECT_EQ(value(m, "surfcast:degree"), "8");
  EXPECT_EQ(value(m, "ImageDescription"), "a torus");
  EXPECT_EQ(value(m, "Software"), "Surfcast");

  // OpenImageIO reads the same pixels and metadata from the file libpng wrote.
  Image viaOiio;
  Metadata mo;
  ASSERT_EQ(oiio().read(path, &viaOiio, mo), "");
  ASSERT_EQ(viaOiio.pixels.size(), back.pixels.size());
  for (std::size_t i = 0; i < back.pixels.size(); ++i) ASSERT_EQ(viaOiio.pixels[i], back.pixels[i]) << i;
  EXPECT_EQ(value(mo, "surfcast:scene"), scene);
  EXPECT_EQ(value(mo, "ImageDescription"), "a torus");
  fs::remove(path);
}

// The image data deflated in parts on threads (io/png_idat.h) is one valid zlib stream (its
// Adler-32 checked by inflate) of the up-filtered rows, for any number of parts.
TEST(ImageCodecs, PngImageDataInPartsInflatesToTheFilteredRows) {
  const int w = 33, h = 29, channels = 3;
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(w * h * channels));
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<std::uint8_t>((i * 7919) % 251);
  std::vector<std::uint8_t> filtered;
  for (int y = 0; y < h; ++y) {
    filtered.push_back(2);
    for (int x = 0; x < w * channels; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w * channels + x);
      filtered.push_back(static_cast<std::uint8_t>(rows[i] - (y > 0 ? rows[i - w * channels] : 0)));
    }
  }
  for (int parts : {1, 2, 3, 7, 29, 40})
    for (int level : {1, 3}) {
      const std::vector<std::uint8_t> z = pngImageData(rows.data(), w, h, channels, level, parts);
      std::vector<std::uint8_t> out(filtered.size() + 16);
      uLongf size = static_cast<uLongf>(out.size());
      ASSERT_EQ(uncompress(out.data(), &size, z.data(), static_cast<uLong>(z.size())), Z_OK) << parts;
      out.resize(size);
      EXPECT_EQ(out, filtered) << parts << " parts, level " << level;
    }
}

// A render-sized image (deflated in parts where there are cores): libpng and OpenImageIO read
// back the same pixels.
TEST(ImageCodecs, LargePngReadsTheSameBothWays) {
  const std::string path = (fs::temp_directory_path() / "surfcast-codec-large.png").string();
  const Image img = gradient(600, 520);
  io::writeImage(path, img, {{"surfcast:degree", "6"}});
  const Image back = io::readImage(path);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  for (std::size_t i = 0; i < img.pixels.size(); ++i) ASSERT_NEAR(back.pixels[i], img.pixels[i], 1.0 / 255.0) << i;
  Image viaOiio;
  Metadata mo;
  ASSERT_EQ(oiio().read(path, &viaOiio, mo), "");
  ASSERT_EQ(viaOiio.pixels.size(), back.pixels.size());
  for (std::size_t i = 0; i < back.pixels.size(); ++i) ASSERT_EQ(viaOiio.pixels[i], back.pixels[i]) << i;
  EXPECT_EQ(value(mo, "surfcast:degree"), "6");
  fs::remove(path);
}

TEST(ImageCodecs, PngWrittenByOpenImageIoReadsTheSame) {
  // The golden references were written through OpenImageIO before the codec split.
  const std::string path = std::string(SURFCAST_TESTS) + "/golden/barth-sextic.png";
  Metadata viaPng, viaOiio;
  Image a, b;
  ASSERT_EQ(pngCodec().read(path, &a, viaPng), "");
  ASSERT_EQ(oiio().read(path, &b, viaOiio), "");
  ASSERT_GT(a.width, 0);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    ASSERT_EQ(a.pixels[i], b.pixels[i]) << i << " of " << a.pixels.size();
  EXPECT_EQ(value(viaPng, "surfcast:reference"), value(viaOiio, "surfcast:reference"));
  EXPECT_NE(value(viaPng, "surfcast:reference"), "<missing>");
}

TEST(ImageCodecs, ExrGoesThroughThePlugin) {
  const std::string path = (fs::temp_directory_path() / "surfcast-codec-test.exr").string();
  Image img(4, 3, 5);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    img.pixels[i] = 0.1f * static_cast<float>(i) - 2.0f; // float, negative too
  io::writeImage(path, img, {{"surfcast:degree", "6"}}, {"R", "G", "B", "A", "Z"});
  Metadata m;
  const Image back = io::readImage(path, &m); // RGBA of it
  ASSERT_EQ(back.width, 4);
  for (int i = 0; i < 12; ++i)
    for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(back.pixels[4 * i + c], img.pixels[5 * i + c]);
  EXPECT_EQ(value(m, "surfcast:degree"), "6");
  fs::remove(path);
}

TEST(ImageCodecs, ABrokenPngIsAClearError) {
  const std::string path = (fs::temp_directory_path() / "surfcast-not-a.png").string();
  std::ofstream(path) << "this is not a PNG";
  try {
    io::readImage(path);
    FAIL() << "read a text file as PNG";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("not a PNG file"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << std::string(40, '\0'); // truncated
  EXPECT_THROW(io::readImage(path), IoError);
  fs::remove(path);
}

} // namespace
} // namespace sc::io
