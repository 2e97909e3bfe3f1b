// Reading a small text input whole: a scene, a study or a packing file.
#pragma once

#include <string>

namespace liqcrit::io {

// The contents of `path`, a regular, non-empty file of at most 64 MiB (a device such as
// /dev/zero would be read forever). `what` names it in messages ("scene", "study",
// "packing"): InputError "WHAT PATH: no such file" (is a directory, is not a regular file, is
// empty, is larger than 64 MiB, cannot open).
std::string readTextFile(const std::string& path, const char* what);

}  // namespace liqcrit::io
