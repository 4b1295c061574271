#include <iostream>

#include "cli/command.h"
#include "voxscene/train/ldm_trainer.h"

namespace voxscene::cli {

Action setupEvalLdm(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<LdmEvalOptions>();
  sub.add_option("--model", opt->run, "Run folder of `voxscene train-ldm` (checkpoint.pt) or a model package (model.json)")->required();
  sub.add_option("--data", opt->data, "Block folder (output of `voxscene blocks`)")->required();
  sub.add_option("--rooms", opt->rooms, "Room folders the blocks came from (default: the one index.json names)");
  sub.add_option("--vqvae", opt->vqvae, "VQ-VAE run folder (default: the one the LDM was trained with)");
  sub.add_option("--profile", opt->profile, "Anchor noise: exact, or a profile of --noise-profiles (jitter, heavy, crowd)");
  sub.add_option("--noise-profiles", opt->noise_profiles, "Noise profile file");
  sub.add_option("--split", opt->split, "Split to evaluate (train | val | test)");
  sub.add_option("--max-blocks", opt->max_blocks, "Evaluate at most this many objects (0: all)")
      ->check(CLI::Range(0, 1000000000));
  addSamplerOption(sub, opt->sampler, "ddim | ddpm (default: ldm.sampler of the run)");
  sub.add_option("--steps", opt->steps, "DDIM steps (default: ldm.sample_steps of the run)")
      ->check(CLI::Range(1, 100000));
  sub.add_option("--batch", opt->batch, "Objects sampled together")
      ->check(CLI::Range(1, 4096));
  return [opt, &common] {
    opt->device = common.device;
    opt->seed = common.seed;
    const LdmEvalResult r = evalLdm(*opt);
    Json out = toJson(r);
    out["split"] = opt->split;
    std::cout << out.dump() << "\n";
  };
}

}  // namespace voxscene::cli
