// thread_cpu_ms(): CPU time of the calling thread, for the benchmark commands.
//
// The cost of work on one core, robust to the other processes sharing the
// machine (the commands report wall time next to it where it matters).
// Thread safety: any thread (each reads its own clock).
#pragma once

#include <ctime>

namespace ft::cli {

inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace ft::cli
