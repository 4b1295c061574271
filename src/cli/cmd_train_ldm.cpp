#include "cli/training_command.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/train/ldm_trainer.h"

namespace voxscene::cli {

Action setupTrainLdm(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<LdmTrainOptions>();
  auto launch = std::make_shared<LaunchRequest>();
  auto no_shift = std::make_shared<bool>(false);
  auto no_pending = std::make_shared<bool>(false);
  addTrainingFlags(sub, *opt, *launch, "ldm");
  sub.add_option("--vqvae", opt->vqvae, "Run folder of `voxscene train-vqvae` (its latents are z_0)")->required();
  sub.add_flag("--no-anchor-shift", *no_shift, "Train without the anchor shift δ and block shift δ_l (ablation)");
  sub.add_flag("--no-pending", *no_pending, "Train without the pending-anchor condition c_p (ablation)");
  return [opt, launch, no_shift, no_pending, &common] {
    guardOutput(opt->out, OutputKind::kTrainingRun, {opt->data, opt->vqvae});
    opt->config = resolveConfig(common);
    if (*no_shift) opt->config.ldm.anchor_shift = false;
    if (*no_pending) opt->config.ldm.pending = false;
    runTraining(*opt, *launch, common, [](const LdmTrainOptions& o) { return trainLdm(o); });
  };
}

}  // namespace voxscene::cli
