// The time base of capture timestamps and latency: microseconds on the steady
// clock (CLOCK_MONOTONIC on Linux, the clock V4L2 stamps buffers with).
// Thread safety: any thread.
#pragma once

#include <chrono>
#include <cstdint>

namespace ft {

inline int64_t steady_clock_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace ft
