#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sc::io {
namespace fs = std::filesystem;
namespace {

// What lies at a path once its links are followed.
struct Resolved {
  std::string path;       // the final target
  bool exists = false;    // whether something is there
  struct stat status {};  // and what (when it exists)
};

// Follows symbolic links as open() would (at most 40, as Linux does), so that a link at -o is
// written through and not replaced by a plain file.
Resolved resolve(const std::string& path) {
  Resolved r{path};
  for (int links = 0;; ++links) {
    if (lstat(r.path.c_str(), &r.status) != 0) {
      if (errno != ENOENT)
        throw IoError("output " + path + ": " + std::strerror(errno) + ": choose another output path");
      r.exists = false;
      return r;
    }
    if (!S_ISLNK(r.status.st_mode)) {
      r.exists = true;
      return r;
    }
    if (links == 40) throw IoError("output " + path + ": too many levels of symbolic links: fix the link");
    std::error_code ec;
    const fs::path to = fs::read_symlink(r.path, ec);
    if (ec) throw IoError("output " + path + ": cannot read the link (" + ec.message() + ")");
    r.path = (to.is_absolute() ? to : fs::path(r.path).parent_path() / to).string();
  }
}

std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

void checkFolderWritable(const std::string& path, const std::string& shown) {
  const fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw IoError("output folder " + dir.string() + " does not exist" +
                  (shown != path ? " (" + shown + " links there)" : std::string()) +
                  ": create it or choose another output path");
  if (access(dir.empty() ? "." : dir.c_str(), W_OK) != 0)
    throw IoError("output folder " + (dir.empty() ? std::string(".") : dir.string()) +
                  " is not writable: choose another output path");
}

// Copies the file at from into fd, every write checked (a pipe may take a part at a time).
std::string copyInto(const std::string& from, int fd) {
  std::ifstream in(from, std::ios::binary);
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const char* p = buffer.data();
    auto left = static_cast<std::size_t>(in.gcount());
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return std::strerror(errno);
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  return in.bad() ? std::string("cannot read the temporary file back") : std::string();
}

void writeThrough(const std::string& path, const std::function<std::string(const std::string&)>& write,
                  const std::string& ext) {
  const bool standardOutput = path == kStandardOutput;
  const std::string shown = standardOutput ? std::string("standard output") : path;
  std::string temp = (fs::temp_directory_path() / ("surfcast-XXXXXX" + ext)).string();
  const int tempFd = mkstemps(temp.data(), static_cast<int>(ext.size()));
  if (tempFd < 0) throw IoError("cannot write " + shown + ": no temporary file (" + std::strerror(errno) + ")");
  close(tempFd);
  std::string why = write(temp);
  if (why.empty()) {
    std::fflush(stdout);
    const int fd = standardOutput ? STDOUT_FILENO : open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
      why = std::strerror(errno);
    } else {
      why = copyInto(temp, fd);
      if (!standardOutput && close(fd) != 0 && why.empty()) why = std::strerror(errno);
    }
  }
  std::error_code ec;
  fs::remove(temp, ec);
  if (!why.empty()) throw IoError("cannot write " + shown + ": " + why);
}

// What is at an output path, inspected once: how it is written, and the file a plain write
// replaces (its links followed).
struct Output {
  OutputKind kind = OutputKind::File;
  Resolved target;
};

Output inspect(const std::string& path) {
  if (path == kStandardOutput) return {OutputKind::Stream, {path}};
  if (path.empty()) throw IoError("output path is empty: name a file");
  const Resolved r = resolve(path);
  if (r.exists && (S_ISCHR(r.status.st_mode) || S_ISFIFO(r.status.st_mode))) return {OutputKind::Stream, r};
  if (r.exists && !S_ISREG(r.status.st_mode))
    throw IoError("output " + path + " is " + kindOf(r.status.st_mode) +
                  (S_ISDIR(r.status.st_mode) ? ": name a file in it" : ": surfcast does not replace it; name a file"));
  checkFolderWritable(r.path, path);
  return {OutputKind::File, r};
}

// The temporary name for a plain file: its folder, hidden, with the extension ext (OpenImageIO
// picks the format by it).
std::string temporaryPathFor(const std::string& path, const std::string& ext) {
  const fs::path target(path);
  return (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) + ext)).string();
}

} // namespace

OutputKind checkOutputPath(const std::string& path) { return inspect(path).kind; }

void writeAtomically(const std::string& path, const std::function<std::string(const std::string&)>& write,
                     const std::string& ext) {
  const Output out = inspect(path);
  // The format is chosen by the path given (a link's target may be named otherwise).
  const std::string extension = ext.empty() ? fs::path(path).extension().string() : ext;
  if (out.kind == OutputKind::Stream) {
    writeThrough(path, write, extension);
    return;
  }
  const std::string temp = temporaryPathFor(out.target.path, extension);
  const std::string why = write(temp);
  std::error_code ec;
  if (!why.empty()) {
    fs::remove(temp, ec);
    throw IoError("cannot write " + path + ": " + why);
  }
  // A replaced file keeps its permissions (a private 0600 file stays private).
  if (out.target.exists) chmod(temp.c_str(), out.target.status.st_mode & 07777);
  fs::rename(temp, out.target.path, ec);
  if (ec) {
    const std::string message = ec.message();
    fs::remove(temp, ec);
    throw IoError("cannot write " + path + ": " + message + ": choose another output path");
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
