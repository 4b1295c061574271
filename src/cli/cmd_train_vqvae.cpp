#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "cli/launch_flags.h"
#include "cli/sigint.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/train/vqvae_trainer.h"

namespace voxscene::cli {

Action setupTrainVqvae(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<VqvaeTrainOptions>();
  auto no_sdf = std::make_shared<bool>(false);
  sub.add_option("--data", opt->data, "Block folder (output of `voxscene blocks`)")->required();
  sub.add_option("--out", opt->out, "Run folder (checkpoint.pt, config.json, log.jsonl)")->required();
  sub.add_option("--steps", opt->steps, "Total optimiser steps to reach (default: vqvae.steps)")
      ->check(CLI::Range(1, 1000000000));
  sub.add_option("--batch", opt->batch, "Blocks per step (default: vqvae.batch_size)")
      ->check(CLI::Range(1, 4096));
  sub.add_flag("--resume", opt->resume, "Continue from RUN/checkpoint.pt");
  auto launch = std::make_shared<LaunchRequest>();
  addLaunchFlags(sub, *launch);
  sub.add_flag("--no-sdf-head", *no_sdf, "Train without the auxiliary SDF head (ablation)");
  return [opt, launch, no_sdf, &common] {
    guardOutput(opt->out, OutputKind::kTrainingRun, {opt->data});
    opt->config = resolveConfig(common);
    if (*no_sdf) opt->config.vqvae.sdf_head = false;
    opt->device = common.device;
    opt->seed = common.seed;
    opt->parallel = startRank(*launch);
    opt->command_line = common.command_line;
    SigintGuard sigint;
    opt->stop = sigint.flag();
    const VqvaeTrainResult r = trainVqvae(*opt);
    Json out = toJson(r);
    out["out"] = opt->out.string();
    std::cout << out.dump() << "\n";
  };
}

}  // namespace voxscene::cli
