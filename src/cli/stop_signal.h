// Stopping a training command without losing its work: the first SIGINT (Ctrl-C) or
// SIGTERM (what Slurm and `kill` send before they kill, e.g. at a time limit) sets a flag
// the loop polls; it saves a checkpoint and returns. The command then exits 128 + the
// signal (130, 143), as a killed program would, so a script running it stops instead of
// taking the half-trained run for a finished one. The handlers are installed only while
// the guard lives.
#pragma once

#include <atomic>
#include <csignal>

namespace voxscene::cli {

inline std::atomic<bool> g_stop_requested{false};
inline std::atomic<int> g_stop_signal{0};
extern "C" inline void voxsceneOnStopSignal(int signal) {
  g_stop_signal.store(signal);
  g_stop_requested.store(true);
}

// Thrown after a stopped command has saved its work and printed its result; main returns
// `code` without an error message.
struct StoppedBySignal {
  int code;
};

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
  // The exit status of a program killed by the signal received (143 if none was).
  int exitCode() const { return 128 + (g_stop_signal.load() ? g_stop_signal.load() : SIGTERM); }

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace voxscene::cli
