// The exception firewall every exported function runs inside (C ABI rule 4).
//
// Represents: the boundary between the C++ core and C callers. guarded() runs a
// body, turns ft::Error, cv::Exception, std::bad_alloc and anything else into an
// ft_status, and records the message thread-locally (ft_last_error) and on the
// handle when there is one (ft_tracker_error).
// Thread safety: the thread-local message is per thread; a handle's message is
// written only by the thread using the handle (rule 6).
#pragma once

#include <string>

#include "facetrack.h"

namespace ft {

// Records a failure and returns its status.
ft_status record_failure(std::string* handle_error, ft_status status, const std::string& message);

// Implemented in firewall.cpp; catches everything the body throws.
template <typename Body>
ft_status guarded(std::string* handle_error, Body&& body) noexcept;

ft_status translate_current_exception(std::string* handle_error) noexcept;

template <typename Body>
ft_status guarded(std::string* handle_error, Body&& body) noexcept {
  try {
    body();
    return FT_OK;
  } catch (...) {
    return translate_current_exception(handle_error);
  }
}

}  // namespace ft
