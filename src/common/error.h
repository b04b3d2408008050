// ft::Error - the one exception type the stages throw across internal calls.
//
// Represents: a failure with its kind (ft::Status) and a message that names the
// problem. The C ABI firewall (src/capi) turns it into the returned ft_status
// and the text of ft_last_error()/ft_tracker_error().
// Thread safety: a value type; safe to copy between threads.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/status.h"

namespace ft {

class Error : public std::runtime_error {
 public:
  Error(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  Status status() const noexcept { return status_; }

 private:
  Status status_;
};

// printf-style message builder, so call sites read as one line:
//   throw Error(Status::kBadStride, format("stride %d < row of %d bytes", s, r));
template <typename... Args>
std::string format(const char* fmt, Args... args) {
  int n = std::snprintf(nullptr, 0, fmt, args...);
  if (n <= 0) return std::string(fmt);
  std::string out(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(&out[0], out.size(), fmt, args...);
  out.resize(static_cast<size_t>(n));
  return out;
}

// Overload without arguments: avoids format-security warnings on plain text.
inline std::string format(const char* text) { return std::string(text); }

}  // namespace ft
