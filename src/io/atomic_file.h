// Whole-file writes that never leave a truncated file and never destroy what is at the path.
// A plain file (or none) is written to a hidden temporary file in the target's folder and renamed
// over it (rename is atomic within a folder). A symbolic link is followed: its target is replaced
// that way, the link stays. A character device or FIFO (/dev/null, a pipe) and "-" (standard
// output) are written through: the bytes go to a temporary file first (a codec may need to seek),
// then are copied into it, every write checked. A folder, a block device or a socket is refused.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace sc::io {

// A file that cannot be read or written: one line, what and where. The app turns it into
// exit code 3 (app/exit_codes.h); io knows nothing of exit codes.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The path that names standard output in -o.
inline constexpr const char* kStandardOutput = "-";

// How an output path is written (above).
enum class OutputKind { File, Stream };

// Resolves links and checks what is at path: Stream for "-", a character device or a FIFO;
// File for a plain file or nothing (then its folder must exist and be writable). Throws IoError
// for a folder, a block device, a socket, a dangling or looping link, or a missing or read-only
// folder, saying what to do.
OutputKind checkOutputPath(const std::string& path);

// Checks path (checkOutputPath), runs write(temporaryPath) (it returns an error text, empty on
// success), and puts the result at path as above. On any failure the temporary file is removed
// and IoError thrown; a plain file at path is untouched. ext is the temporary file's extension
// where path is a stream (it has none of its own to give the format).
void writeAtomically(const std::string& path, const std::function<std::string(const std::string&)>& write,
                     const std::string& ext = "");

// writeAtomically for a text.
void writeTextFile(const std::string& path, const std::string& text);

} // namespace sc::io
