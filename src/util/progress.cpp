#include "voxscene/util/progress.h"

#include <spdlog/spdlog.h>

namespace voxscene {

Progress::Progress(std::string what, std::size_t total, double interval_s)
    : what_(std::move(what)), total_(total), interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::step(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  count_ += n;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() >= interval_s_) {
    last_ = now;
    log(false);
  }
}

void Progress::done() {
  std::lock_guard<std::mutex> lock(mutex_);
  log(true);
}

void Progress::log(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? count_ / elapsed : 0.0;
  if (final) {
    spdlog::info("{}: {}/{} done in {:.1f} s ({:.2f}/s)", what_, count_, total_, elapsed, rate);
  } else {
    const double eta = rate > 0 ? (total_ - count_) / rate : 0.0;
    spdlog::info("{}: {}/{} ({:.2f}/s, ETA {:.0f} s)", what_, count_, total_, rate, eta);
  }
}

}  // namespace voxscene
