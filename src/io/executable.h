// The folder of the running executable, from /proc/self/exe: where Surfcast finds its plugin
// (io/image_io.cpp) and its data (app/gallery.cpp), so that a moved install still works.
// Empty when it cannot be read.
#pragma once

#include <filesystem>

namespace sc::io {

inline std::filesystem::path executableDirectory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

} // namespace sc::io
