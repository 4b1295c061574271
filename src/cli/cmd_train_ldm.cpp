#include <iostream>

#include "cli/command.h"
#include "cli/launch_flags.h"
#include "cli/sigint.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/train/ldm_trainer.h"

namespace voxscene::cli {

Action setupTrainLdm(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<LdmTrainOptions>();
  auto no_shift = std::make_shared<bool>(false);
  auto no_pending = std::make_shared<bool>(false);
  sub.add_option("--data", opt->data, "Block folder (output of `voxscene blocks`)")->required();
  sub.add_option("--vqvae", opt->vqvae, "Run folder of `voxscene train-vqvae` (its latents are z_0)")->required();
  sub.add_option("--out", opt->out, "Run folder (checkpoint.pt, config.json, log.jsonl)")->required();
  sub.add_option("--steps", opt->steps, "Total optimiser steps to reach (default: ldm.steps)")
      ->check(CLI::Range(1, 1000000000));
  sub.add_option("--batch", opt->batch, "Blocks per step (default: ldm.batch_size)")
      ->check(CLI::Range(1, 4096));
  sub.add_flag("--resume", opt->resume, "Continue from RUN/checkpoint.pt");
  auto launch = std::make_shared<LaunchRequest>();
  addLaunchFlags(sub, *launch);
  sub.add_flag("--no-anchor-shift", *no_shift, "Train without the anchor shift δ and block shift δ_l (ablation)");
  sub.add_flag("--no-pending", *no_pending, "Train without the pending-anchor condition c_p (ablation)");
  return [opt, launch, no_shift, no_pending, &common] {
    guardOutput(opt->out, OutputKind::kTrainingRun, {opt->data, opt->vqvae});
    opt->config = resolveConfig(common);
    if (*no_shift) opt->config.ldm.anchor_shift = false;
    if (*no_pending) opt->config.ldm.pending = false;
    opt->device = common.device;
    opt->seed = common.seed;
    opt->parallel = startRank(*launch);
    opt->command_line = common.command_line;
    SigintGuard sigint;
    opt->stop = sigint.flag();
    const LdmTrainResult r = trainLdm(*opt);
    Json out = toJson(r);
    out["out"] = opt->out.string();
    std::cout << out.dump() << "\n";
  };
}

}  // namespace voxscene::cli
