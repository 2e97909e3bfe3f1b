// Output paths are checked before any work, so that a long run never fails at its end because
// its file cannot be written: the directory exists, the path is not a directory, both allow
// writing, and the names fit the file system (the file's with room for its .partial suffix).
// One-line InputErrors name the option and the path (cut to 80 characters).
#pragma once

#include <string>

namespace liqcrit::io {

// `option` names the flag in messages ("--out"). "-" (stdout) always passes.
void checkOutputPath(const std::string& option, const std::string& path);

}  // namespace liqcrit::io
