// Whole-file writes that never leave a truncated file: the bytes go to a hidden temporary file
// in the target's folder and are renamed over the target (rename is atomic within a folder).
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

// Throws IoError when path's folder is missing or not writable.
void checkFolderWritable(const std::string& path);

// The temporary name used for path: same folder, hidden, same extension (OpenImageIO picks the
// format by it).
std::string temporaryPathFor(const std::string& path);

// Checks the folder, runs write(temporaryPath) (it returns an error text, empty on success) and
// renames the result over path. On any failure the temporary file is removed and IoError
// thrown; path is untouched.
void writeAtomically(const std::string& path, const std::function<std::string(const std::string&)>& write);

// writeAtomically for a text.
void writeTextFile(const std::string& path, const std::string& text);

} // namespace sc::io
