#include "io/bilevel_io.h"

#include "io/atomic_file.h"
#include "io/image_io.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sc::io {
namespace {

// The kind: by the extension, else the format's name.
std::string kindOf(const std::string& path, const std::string& format) {
  const std::string ext = std::filesystem::path(path).extension().string();
  for (const char* known : {".pbm", ".pgm", ".xbm", ".ps", ".eps", ".png", ".tif", ".tiff"})
    if (ext == known) return ext == ".tiff" ? ".tif" : ext;
  if (format == "postscript") return ".ps";
  if (format == "encapsulated") return ".eps";
  if (format == "xbm" || format == "tiff" || format == "pgm" || format == "pbm")
    return format == "tiff" ? ".tif" : "." + format;
  throw IoError("output " + path + ": a dithered picture is written as .pbm, .pgm, .xbm, .ps, .eps, .png or .tif (or "
                "dithered_file_format postscript, encapsulated, xbm, tiff, pgm, pbm), not '" +
                (format.empty() ? ext : format) + "'");
}

// The rows packed 8 pixels a byte, most significant bit first, 1 = black (PBM's and
// PostScript's "ink" bit inverted: PBM 1 black; PostScript 1 white, see below).
std::string packed(const Bilevel& b, bool oneIsBlack, bool lsbFirst) {
  std::string out;
  for (int y = 0; y < b.height; ++y)
    for (int x0 = 0; x0 < b.width; x0 += 8) {
      unsigned byte = 0;
      for (int k = 0; k < 8 && x0 + k < b.width; ++k) {
        const bool white = b.white[static_cast<std::size_t>(y) * b.width + x0 + k] != 0;
        if (white != oneIsBlack) byte |= lsbFirst ? (1u << k) : (0x80u >> k);
      }
      out.push_back(static_cast<char>(byte));
    }
  return out;
}

std::string encoded(const std::string& kind, const Bilevel& b, int dpi, const std::string& name) {
  std::ostringstream o;
  if (kind == ".pbm") {
    o << "P4\n" << b.width << " " << b.height << "\n" << packed(b, true, false);
  } else if (kind == ".pgm") {
    o << "P5\n" << b.width << " " << b.height << "\n255\n";
    for (std::uint8_t w : b.white) o.put(static_cast<char>(w ? 255 : 0));
  } else if (kind == ".xbm") {
    const std::string bits = packed(b, true, true);
    o << "#define " << name << "_width " << b.width << "\n#define " << name << "_height " << b.height << "\nstatic unsigned char "
      << name << "_bits[] = {";
    for (std::size_t i = 0; i < bits.size(); ++i) {
      static const char* kHex = "0123456789abcdef";
      const auto v = static_cast<unsigned char>(bits[i]);
      o << (i % 12 == 0 ? "\n  " : " ") << "0x" << kHex[v >> 4] << kHex[v & 15] << (i + 1 < bits.size() ? "," : "");
    }
    o << "};\n";
  } else { // .ps, .eps: one `image` of 1-bit samples (1 white), the picture at dpi on the page
    const double w = 72.0 * b.width / dpi, h = 72.0 * b.height / dpi;
    o << (kind == ".eps" ? "%!PS-Adobe-3.0 EPSF-3.0\n" : "%!PS-Adobe-3.0\n") << "%%BoundingBox: 0 0 "
      << static_cast<int>(w + 0.999) << " " << static_cast<int>(h + 0.999) << "\n%%Creator: surfcast surf\n%%EndComments\n"
      << "gsave\n" << w << " " << h << " scale\n" << b.width << " " << b.height << " 1 [" << b.width << " 0 0 -" << b.height
      << " 0 " << b.height << "]\n{currentfile " << (b.width + 7) / 8 << " string readhexstring pop} image\n";
    const std::string bits = packed(b, false, false);
    static const char* kHex = "0123456789abcdef";
    for (std::size_t i = 0; i < bits.size(); ++i) {
      const auto v = static_cast<unsigned char>(bits[i]);
      o << kHex[v >> 4] << kHex[v & 15] << ((i + 1) % 36 == 0 ? "\n" : "");
    }
    o << "\ngrestore\n" << (kind == ".ps" ? "showpage\n" : "") << "%%EOF\n";
  }
  return o.str();
}

} // namespace

void writeBilevel(const std::string& path, const std::string& format, const Bilevel& b, int dotsPerInch) {
  const std::string kind = kindOf(path, format);
  if (kind == ".png" || kind == ".tif") {
    Image gray(b.width, b.height, 3);
    for (std::size_t i = 0; i < b.white.size(); ++i)
      for (int c = 0; c < 3; ++c) gray.pixels[3 * i + static_cast<std::size_t>(c)] = b.white[i] ? 1.0f : 0.0f;
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".png" || ext == ".tif" || ext == ".tiff") return writeImage(path, gray, {});
    // A name without the format's extension (surf's chmutov_pn_16.pic: .xxx): written beside
    // it with the extension, then renamed.
    const std::string temp = path + ".surfcast" + kind;
    writeImage(temp, gray, {});
    std::filesystem::rename(temp, path);
    return;
  }
  std::string name = std::filesystem::path(path).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  const std::string text = encoded(kind, b, dotsPerInch > 0 ? dotsPerInch : 300, name.empty() ? "surf" : name);
  writeAtomically(
      path,
      [&](const std::string& temp) {
        std::ofstream out(temp, std::ios::binary);
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        return out ? std::string() : std::string("cannot write the file");
      },
      kind);
}

} // namespace sc::io
