#include <iostream>

#include "cli/command.h"
#include "voxscene/train/vqvae_trainer.h"

namespace voxscene::cli {

Action setupEvalVqvae(CLI::App& sub, const CommonOptions& common) {
  struct Opt {
    std::filesystem::path model, data;
    std::string split = "val";
    int batch = 16;
    std::size_t max_blocks = 0;
  };
  auto opt = std::make_shared<Opt>();
  sub.add_option("--model", opt->model, "Run folder of `voxscene train-vqvae`, a model package (data/models/NAME: its VQ-VAE) or a checkpoint")->required();
  sub.add_option("--data", opt->data, "Block folder (output of `voxscene blocks`)")->required();
  sub.add_option("--split", opt->split, "Split to evaluate (train | val | test)");
  sub.add_option("--batch", opt->batch, "Blocks per forward pass")
      ->check(CLI::Range(1, 4096));
  sub.add_option("--max-blocks", opt->max_blocks, "Evaluate at most this many blocks (0: all)")
      ->check(CLI::Range(0, 1000000000));
  return [opt, &common] {
    const VqvaeEvalResult r = evalVqvae(opt->model, opt->data, opt->split, common.device, opt->batch, opt->max_blocks);
    Json out = toJson(r);
    out["split"] = opt->split;
    std::cout << out.dump() << "\n";
  };
}

}  // namespace voxscene::cli
