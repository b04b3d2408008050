// Finds the bundled model files (C ABI: "NULL = the installed/bundled defaults").
//
// Represents: the search order for a default model file name:
//   1. $FACETRACK_MODEL_DIR
//   2. <directory of libfacetrack>/../share/facetrack (a relocated install)
//   3. the install prefix's share/facetrack (compiled in)
//   4. the source tree's models/ (compiled in, so build trees and tests work)
// Promises: the first existing file, or an empty string when none exists.
// Thread safety: reentrant.
#pragma once

#include <string>
#include <vector>

namespace ft {

std::vector<std::string> model_search_dirs();

// A configured path wins as is; otherwise the first hit of file_name in the search dirs.
std::string locate_model(const char* configured_path, const char* file_name);

}  // namespace ft
