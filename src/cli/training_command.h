// What train-vqvae and train-ldm share: the flags --data, --out, --steps, --batch,
// --resume and the launch flags; then the run itself: the shared options, the stop
// signals (a checkpoint at the step reached, then exit 130/143) and the one JSON result.
#pragma once

#include <iostream>
#include <string>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "cli/launch_flags.h"
#include "cli/stop_signal.h"

namespace voxscene::cli {

// `section`: the config section whose steps and batch_size are the defaults ("vqvae", "ldm").
template <class Options>
void addTrainingFlags(CLI::App& sub, Options& opt, LaunchRequest& launch, const std::string& section) {
  sub.add_option("--data", opt.data, "Block folder (output of `voxscene blocks`)")->required();
  sub.add_option("--out", opt.out, "Run folder (checkpoint.pt, config.json, log.jsonl)")->required();
  sub.add_option("--steps", opt.steps, "Total optimiser steps to reach (default: " + section + ".steps)")
      ->check(CLI::Range(1, 1000000000));
  sub.add_option("--batch", opt.batch, "Blocks per step (default: " + section + ".batch_size)")
      ->check(CLI::Range(1, 4096));
  sub.add_flag("--resume", opt.resume, "Continue from RUN/checkpoint.pt");
  addLaunchFlags(sub, launch);
}

// Runs `train(opt)` (opt.config already resolved) and prints its result as JSON.
template <class Options, class Train>
void runTraining(Options& opt, const LaunchRequest& launch, const CommonOptions& common, Train train) {
  opt.device = common.device;
  opt.seed = common.seed;
  opt.parallel = startRank(launch);
  opt.command_line = common.command_line;
  StopSignalGuard stop;
  opt.stop = stop.flag();
  const auto result = train(opt);
  Json out = toJson(result);
  out["out"] = opt.out.string();
  std::cout << out.dump() << "\n";
  if (result.interrupted) {
    spdlog::warn("stopped by a signal at step {}: checkpoint saved in {}; --resume continues", result.last_step,
                 opt.out.string());
    throw StoppedBySignal{stop.exitCode()};
  }
}

}  // namespace voxscene::cli
