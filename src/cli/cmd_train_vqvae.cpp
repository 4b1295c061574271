#include "cli/training_command.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/train/vqvae_trainer.h"

namespace voxscene::cli {

Action setupTrainVqvae(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<VqvaeTrainOptions>();
  auto launch = std::make_shared<LaunchRequest>();
  auto no_sdf = std::make_shared<bool>(false);
  addTrainingFlags(sub, *opt, *launch, "vqvae");
  sub.add_flag("--no-sdf-head", *no_sdf, "Train without the auxiliary SDF head (ablation)");
  return [opt, launch, no_sdf, &common] {
    guardOutput(opt->out, OutputKind::kTrainingRun, {opt->data});
    opt->config = resolveConfig(common);
    if (*no_sdf) opt->config.vqvae.sdf_head = false;
    runTraining(*opt, *launch, common, [](const VqvaeTrainOptions& o) { return trainVqvae(o); });
  };
}

}  // namespace voxscene::cli
