// Whole-file writes that never leave a truncated file: the bytes go to a hidden temporary file
// in the target's folder and are renamed over the target (rename is atomic within a folder).
#pragma once

#include <functional>
#include <string>

namespace sc::app {

// Throws UserError (exit 3) when path's folder is missing or not writable.
void checkFolderWritable(const std::string& path);

// The temporary name used for path: same folder, hidden, same extension (OpenImageIO picks the
// format by it).
std::string temporaryPathFor(const std::string& path);

// Checks the folder, runs write(temporaryPath) (it returns an error text, empty on success) and
// renames the result over path. On any failure the temporary file is removed and UserError
// (exit 3) thrown; path is untouched.
void writeAtomically(const std::string& path, const std::function<std::string(const std::string&)>& write);

// writeAtomically for a text.
void writeTextFile(const std::string& path, const std::string& text);

} // namespace sc::app
