#include "app/surf_output.h"

#include "app/exit_codes.h"
#include "io/bilevel_io.h"

#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sc::app {
namespace {

std::string where(const SurfImage& image) { return image.scene.source + ":" + std::to_string(image.line) + ": "; }

// The extension of color_file_format's format: jpg, png, tiff, sun (Sun raster), else ppm.
std::string formatExtension(const std::string& f) {
  return f == "jpg" || f == "jpeg" ? ".jpg" : f == "png" ? ".png" : f == "tiff" || f == "tif" ? ".tif" : f == "sun" ? ".ras"
                                                                                                                  : ".ppm";
}

bool knownExtension(const std::string& path) {
  return io::knownImageExtension(std::filesystem::path(path).extension().string());
}

// COMMAND run by sh with the file on its standard input.
void pipeTo(const SurfImage& image, const std::string& command, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  // A command that stops reading early must fail with its own status, not kill surfcast.
  struct IgnorePipeSignal {
    void (*previous)(int) = std::signal(SIGPIPE, SIG_IGN);
    ~IgnorePipeSignal() { std::signal(SIGPIPE, previous); }
  } ignore;
  FILE* pipe = popen(command.c_str(), "w");
  if (!pipe) throw UserError{kExitIo, where(image) + "cannot run '" + command + "'"};
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    if (std::fwrite(buffer, 1, static_cast<std::size_t>(in.gcount()), pipe) != static_cast<std::size_t>(in.gcount()))
      break;
  const int status = pclose(pipe);
  if (status != 0)
    throw UserError{kExitIo, where(image) + "'" + command + "' failed (exit " +
                                 std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : status) + ") on the piped image"};
}

} // namespace

void writeSurfPicture(const SurfImage& image, const Image& picture, const io::Metadata& metadata) {
  const bool piped = !image.filename.empty() && image.filename.front() == '|';
  if (image.dithered) {
    if (piped) throw UserError{kExitBadInput, where(image) + "a dithered picture is saved to a file, not piped"};
    try {
      return io::writeBilevel(image.filename, image.ditherFormat, dither(picture, image.dither), image.dither.dotsPerInch);
    } catch (const std::invalid_argument& e) {
      throw UserError{kExitBadInput, where(image) + e.what()};
    }
  }
  if (!piped && knownExtension(image.filename)) return io::writeImage(image.filename, picture, metadata);
  // Piped, or a name that does not say the format: the picture in color_file_format, beside
  // the file (renamed over it) or in a folder of its own (piped).
  const std::string ext = formatExtension(image.format);
  if (!piped) {
    const std::string temp = image.filename + ".surfcast" + ext;
    io::writeImage(temp, picture, metadata);
    std::error_code ec;
    std::filesystem::rename(temp, image.filename, ec);
    if (ec) throw UserError{kExitIo, where(image) + "cannot write " + image.filename + ": " + ec.message()};
    return;
  }
  char folder[] = "/tmp/surfcast-pipe-XXXXXX";
  if (!mkdtemp(folder)) throw UserError{kExitIo, where(image) + "cannot make a temporary folder for the piped image"};
  struct Remove {
    std::filesystem::path folder;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(folder, ec);
    }
  } remove{folder};
  const std::filesystem::path file = std::filesystem::path(folder) / ("image" + ext);
  io::writeImage(file.string(), picture, metadata);
  pipeTo(image, image.filename.substr(1), file);
}

} // namespace sc::app
