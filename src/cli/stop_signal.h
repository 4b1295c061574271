// Stopping a training command without losing its work: the first SIGINT (Ctrl-C) or
// SIGTERM (what Slurm and `kill` send before they kill, e.g. at a time limit) sets a flag
// the loop polls; it saves a checkpoint and returns. The handlers are installed only
// while the guard lives.
#pragma once

#include <atomic>
#include <csignal>

namespace voxscene::cli {

inline std::atomic<bool> g_stop_requested{false};
extern "C" inline void voxsceneOnStopSignal(int) { g_stop_requested.store(true); }

class StopSignalGuard {
 public:
  StopSignalGuard()
      : previous_int_(std::signal(SIGINT, voxsceneOnStopSignal)),
        previous_term_(std::signal(SIGTERM, voxsceneOnStopSignal)) {}
  ~StopSignalGuard() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;
  const std::atomic<bool>* flag() const { return &g_stop_requested; }

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace voxscene::cli
