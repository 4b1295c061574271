#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/blocks/blocks_job.h"
#include "voxscene/config.h"
#include "voxscene/io/atomic_file.h"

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
    prepareOutputFolder(opt->out, "--out");
    opt->config = resolveConfig(common);
    spdlog::info("config: {}", configToJson(opt->config).dump());
    const BlocksJobResult r = runBlocksJob(*opt);
    const double mb = static_cast<double>(r.bytes) / 1e6;
    const double vox = static_cast<double>(r.voxels_free + r.voxels_context + r.voxels_target);
    std::cout << nlohmann::json{{"out", opt->out.string()},
                                {"rooms", r.rooms},
                                {"rooms_read", r.rooms_read},
                                {"blocks", r.blocks},
                                {"blocks_written", r.blocks_written},
                                {"objects_empty_skipped", r.objects_empty},
                                {"blocks_clipped", r.blocks_clipped},
                                {"shards", r.shards},
                                {"shards_written", r.shards_written},
                                {"shards_kept", r.shards_kept},
                                {"mb", mb},
                                {"bytes_per_block", r.blocks ? static_cast<double>(r.bytes) / r.blocks : 0.0},
                                {"seconds", r.seconds},
                                {"blocks_per_s", r.seconds > 0 ? r.blocks_written / r.seconds : 0.0},
                                {"share_free", vox > 0 ? r.voxels_free / vox : 0.0},
                                {"share_context", vox > 0 ? r.voxels_context / vox : 0.0},
                                {"share_target", vox > 0 ? r.voxels_target / vox : 0.0}}
                     .dump()
              << "\n";
  };
}

}  // namespace voxscene::cli
