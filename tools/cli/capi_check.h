// check_call - a C API call's failure as the CLI's exception.
//
// Represents: the commands that drive the tracker through facetrack.h turn a
// failed call into ft::Error, with the call's name and the tracker's (or the
// library's) last error text, so main() prints it as any other failure.
// Thread safety: reads the calling thread's ft_last_error().
#pragma once

#include <string>

#include "capi/status_map.h"
#include "common/error.h"
#include "facetrack.h"

namespace ft::cli {

// Throws when `s` is not FT_OK; `t` may be null (then ft_last_error() is the text).
inline void check_call(ft_status s, ft_tracker* t, const char* what) {
  if (s != FT_OK) throw ft::Error(ft::core_status(s), std::string(what) + ": " + (t ? ft_tracker_error(t) : ft_last_error()));
}

}  // namespace ft::cli
