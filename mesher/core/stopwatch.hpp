#pragma once
// The timers of the stage reports: wall-clock seconds since a point of std::chrono's steady
// clock, and the calling thread's CPU seconds (the background stage's, meaningful on a loaded
// machine too).
#include <time.h>

#include <chrono>

namespace aniquad {

using Clock = std::chrono::steady_clock;

[[nodiscard]] inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU seconds used by the calling thread so far.
[[nodiscard]] inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

[[nodiscard]] inline double cpu_seconds_since(double t0) {
  return thread_cpu_seconds() - t0;
}

}  // namespace aniquad
