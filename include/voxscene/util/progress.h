// Progress of long work (voxelising a dataset, epochs, batches of scenes): logs
// "<what>: i/N (rate/s, ETA)" through spdlog at most once per `interval_s`.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace voxscene {

class Progress {
 public:
  Progress(std::string what, std::size_t total, double interval_s = 2.0);
  // Thread-safe.
  void step(std::size_t n = 1);
  // Logs the final line (count, elapsed, rate).
  void done();
  std::size_t count() const { return count_; }

 private:
  void log(bool final);
  std::string what_;
  std::size_t total_, count_ = 0;
  double interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace voxscene
