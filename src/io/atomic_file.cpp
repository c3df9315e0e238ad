#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace sc::io {
namespace fs = std::filesystem;

void checkFolderWritable(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw IoError("output folder " + dir.string() + " does not exist: create it or choose another output path");
  if (access(dir.empty() ? "." : dir.c_str(), W_OK) != 0)
    throw IoError("output folder " + (dir.empty() ? std::string(".") : dir.string()) +
                  " is not writable: choose another output path");
}

std::string temporaryPathFor(const std::string& path) {
  const fs::path target(path);
  return (target.parent_path() /
          ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) + target.extension().string()))
      .string();
}

void writeAtomically(const std::string& path, const std::function<std::string(const std::string&)>& write) {
  checkFolderWritable(path);
  const std::string temp = temporaryPathFor(path);
  const std::string why = write(temp);
  std::error_code ec;
  if (!why.empty()) {
    fs::remove(temp, ec);
    throw IoError("cannot write " + path + ": " + why);
  }
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw IoError("cannot write " + path + ": rename failed (" + ec.message() + ")");
  }
}

void writeTextFile(const std::string& path, const std::string& text) {
  writeAtomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    return out ? std::string() : std::string("write failed (disk full?)");
  });
}

} // namespace sc::io
