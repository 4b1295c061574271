#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/blocks/blocks_job.h"
#include "voxscene/config.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"

namespace voxscene::cli {

Action setupBlocks(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<BlocksJobOptions>();
  sub.add_option("--rooms", opt->rooms, "Folder of room folders (output of `voxscene voxelize`)")->required();
  sub.add_option("--out", opt->out, "Output folder (index.json + shard-NNNNN.vxb)")->required();
  sub.add_option("--split-file", opt->split_files,
                 "splits.json of `voxscene synth` (train/val/test scene ids); repeat it for rooms of several "
                 "`synth` runs");
  sub.add_option("--blocks-per-shard", opt->blocks_per_shard, "Blocks per shard (a shard closes at the room "
                                                              "that reaches it)")
      ->check(CLI::Range(1, 100000000));
  return [opt, &common] {
    std::vector<std::filesystem::path> inputs = {opt->rooms};
    inputs.insert(inputs.end(), opt->split_files.begin(), opt->split_files.end());
    guardOutput(opt->out, OutputKind::kBlocks, inputs);
    opt->config = resolveConfig(common);
    spdlog::info("config: {}", configToJson(opt->config).dump());
    const BlocksJobResult r = runBlocksJob(*opt);
    Json j = toJson(r);
    j["out"] = opt->out.string();
    std::cout << j.dump() << "\n";
  };
}

}  // namespace voxscene::cli
