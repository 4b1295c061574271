// Ctrl-C for the training commands: the first SIGINT sets a flag the loop polls (it
// saves a checkpoint and returns); the handler is installed only while the guard lives.
#pragma once

#include <atomic>
#include <csignal>

namespace voxscene::cli {

inline std::atomic<bool> g_sigint_stop{false};
extern "C" inline void voxsceneOnSigint(int) { g_sigint_stop.store(true); }

class SigintGuard {
 public:
  SigintGuard() : previous_(std::signal(SIGINT, voxsceneOnSigint)) {}
  ~SigintGuard() { std::signal(SIGINT, previous_); }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;
  const std::atomic<bool>* flag() const { return &g_sigint_stop; }

 private:
  void (*previous_)(int);
};

}  // namespace voxscene::cli
