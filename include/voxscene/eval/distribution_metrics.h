// The distribution metrics of `voxscene evaluate` (the paper's FID column; KID and the
// category KL of ATISS / DiffuScene beside it), over the whole set of scenes:
//  - KL(P_gt ‖ Q_generated) of the class frequencies of the placed objects (needs --gt);
//  - FID and KID (image_metrics.h, clean-fid's protocol) between the 256² top-down
//    semantic renders of the result scenes, rendered here, and the real images: a
//    folder of PNGs (`real_pngs`, e.g. `voxscene render HOUSES --view top` of the
//    ground-truth 3D-FRONT rooms with their true meshes), or else the same renders of
//    the --gt result folders (objects without an asset are drawn as their boxes there).
// Needs an Inception TorchScript (`--inception FILE`; how to get one: image_metrics.h).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "voxscene/io/json_io.h"
#include "voxscene/util/device.h"

namespace voxscene {

struct DistributionOptions {
  std::filesystem::path inception;  // empty: no FID / KID
  std::filesystem::path real_pngs;  // folder of real top-down PNGs; empty: render the GT folders
  std::filesystem::path renders;    // where the renders go (generated/, real/)
  int image_size = 256;
  int kid_subsets = 100, kid_subset_size = 1000;
  int threads = 0;
  Device device = Device::kCpu;
};

// Class counts of the placed objects of result folders (KL's P and Q).
std::map<std::string, double> placedClassCounts(const std::vector<std::filesystem::path>& folders);

// The top-down semantic render of each result folder, written to `dir`/<scene_id>.png.
std::vector<std::filesystem::path> renderTopdowns(const std::vector<std::filesystem::path>& folders,
                                                  const std::filesystem::path& dir, int size, int threads);

// {"KL"} when `gt` is not empty; plus {"FID", "KID", "fid_images": {generated, real},
// "fid_network"} with an Inception file. Throws IoError / FormatError naming the file.
Json distributionMetrics(const std::vector<std::filesystem::path>& results, const std::vector<std::filesystem::path>& gt,
                         const DistributionOptions& opt);

}  // namespace voxscene
