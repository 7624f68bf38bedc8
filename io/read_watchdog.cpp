// The read watchdog of io::set_read_time_limit (see read_mesh.hpp): HDF5 can loop forever on a
// damaged file, and a thread that is inside HDF5 cannot be stopped, only the process.
#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "io/h5_util.hpp"
#include "io/read_mesh.hpp"

namespace aniquad::io {
namespace {

struct Limit {
  double base_seconds = 0.0;
  std::function<void(const std::string&)> on_timeout;
};

Limit& limit() {
  static Limit l;
  return l;
}

}  // namespace

void set_read_time_limit(double base_seconds, std::function<void(const std::string&)> on_timeout) {
  limit() = Limit{base_seconds, std::move(on_timeout)};
}

namespace h5 {

struct ReadWatchdog::State {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::thread thread;
};

ReadWatchdog::ReadWatchdog(const std::string& path) {
  const Limit l = limit();
  if (!l.on_timeout || path.empty()) return;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  const double seconds = l.base_seconds + (ec ? 0.0 : static_cast<double>(bytes) / 20e6);
  state_ = std::make_shared<State>();
  state_->thread = std::thread([s = state_, seconds, path, on_timeout = l.on_timeout] {
    std::unique_lock<std::mutex> lock(s->m);
    if (s->cv.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return s->done; })) return;
    on_timeout(
        fmt::format("{}: HDF5 is still reading it after {:.0f} s (a damaged file that the HDF5 library "
                    "loops on)",
                    path, seconds));
  });
}

ReadWatchdog::~ReadWatchdog() {
  if (!state_) return;
  {
    const std::lock_guard<std::mutex> lock(state_->m);
    state_->done = true;
  }
  state_->cv.notify_all();
  state_->thread.join();
}

}  // namespace h5
}  // namespace aniquad::io
