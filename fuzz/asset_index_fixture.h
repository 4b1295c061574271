// The world an asset index is checked against at load (AssetIndex::load): a config and a
// CAD folder whose model_info.json hash the index must carry. fuzz_asset_index and the
// index seed of make_seeds share it, so that seeds pass the staleness checks and the
// fuzzer reaches the model list and the grids.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "voxscene/config.h"

namespace voxscene::fuzz {

// K_A = 4: 64 cells (128 bytes) a model keeps inputs small enough to mutate quickly.
inline ProjectConfig indexConfig() {
  ProjectConfig cfg;
  cfg.retrieve.asset_resolution = 4;
  return cfg;
}

// The CAD folder, relative: the index names it as future_root "cad", resolved against
// the working directory, which InFolder sets to the per-process scratch folder.
inline constexpr const char* kCadFolder = "cad";
inline constexpr const char* kModelInfo = R"([{"model_id": "bed-1", "category": "Double Bed"}])";

inline void writeCadFolder(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / kCadFolder);
  std::ofstream(dir / kCadFolder / "model_info.json", std::ios::binary | std::ios::trunc) << kModelInfo;
}

// The working directory set to `dir` for one scope (libFuzzer's own corpus paths stay
// as given: they are only used outside the scope).
class InFolder {
 public:
  explicit InFolder(const std::filesystem::path& dir) : back_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~InFolder() { std::filesystem::current_path(back_); }
  InFolder(const InFolder&) = delete;
  InFolder& operator=(const InFolder&) = delete;

 private:
  std::filesystem::path back_;
};

}  // namespace voxscene::fuzz
