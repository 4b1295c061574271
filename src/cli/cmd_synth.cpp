#include <iomanip>
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/synth/synth.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene::cli {

Action setupSynth(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<SynthOptions>();
  sub.add_option("--room-type", opt->room_type, "bedroom|livingroom|diningroom|shelf")
      ->required()
      ->check(CLI::IsMember({"bedroom", "livingroom", "diningroom", "shelf"}));
  sub.add_option("--count", opt->count, "Number of scenes")->required()->check(CLI::PositiveNumber);
  sub.add_option("--future", opt->future, "Input CAD folder (3D-FUTURE format, e.g. from assets import-sh3d)")
      ->required();
  sub.add_option("--out", opt->out, "Output folder (houses/, future/, anchors/, splits.json)")->required();
  sub.add_option("--noise-profiles", opt->noise_profiles, "Noise profiles (default configs/noise_profiles.json)");
  sub.add_option("--holdout", opt->holdout_share, "Share of each class's models seen only in test scenes")
      ->check(finiteIn(0, 0.99));
  sub.add_option("--ascii", opt->ascii_views, "Print ASCII top views of the first N scenes")
      ->check(CLI::Range(0, 1000000));
  return [opt, &common] {
    guardOutput(opt->out, OutputKind::kSynth, {opt->future, opt->noise_profiles});
    opt->seed = common.seed;
    opt->threads = common.threads;
    // The collision check runs at the voxel size the scenes will be voxelised at: the
    // --config's when one is given, else the room type's default config.
    if (!common.config.empty()) {
      const ProjectConfig cfg = resolveConfig(common);
      opt->voxel_size = cfg.voxel.voxel_size;
      opt->voxelize = voxelizeOptions(cfg.voxel);
    }
    const SynthResult r = runSynth(*opt);
    std::cerr << r.ascii;  // pictures for the eye; the result on stdout
    int per_split[3] = {0, 0, 0};
    for (const auto& s : r.scenes) per_split[s.split == "train" ? 0 : s.split == "val" ? 1 : 2]++;
    Json stats = Json::object();
    for (const auto& [k, v] : r.stats)
      if (k.rfind("class_", 0) != 0) stats[k] = v;
    std::cout << Json{{"room_type", opt->room_type},
                      {"scenes", r.scenes.size()},
                      {"train", per_split[0]},
                      {"val", per_split[1]},
                      {"test", per_split[2]},
                      {"out", opt->out.string()},
                      {"seconds", r.seconds},
                      {"models", r.models_used},
                      {"voxelizations", r.voxelizations},
                      {"candidates", r.candidates},
                      {"rejected", r.rejected},  // by the box test or the voxel check
                      {"stats", stats}}
                     .dump()
              << "\n";
  };
}

}  // namespace voxscene::cli
