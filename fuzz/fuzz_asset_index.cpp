// libFuzzer target: a `.vsidx` asset index (AssetIndex::load: magic, header length, JSON
// header, staleness checks, model list, K^3 distance grids) against the fixed config and
// CAD folder of asset_index_fixture.h.
#include <cstddef>
#include <cstdint>

#include "asset_index_fixture.h"
#include "fuzz_common.h"
#include "voxscene/retrieve/asset_index.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  fuzz::writeCadFolder(fuzz::scratchDir());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ProjectConfig cfg = fuzz::indexConfig();
  const auto path = fuzz::writeInput("assets.vsidx", data, size);
  fuzz::InFolder here(fuzz::scratchDir());
  fuzz::expectOnlyVoxsceneErrors("AssetIndex::load", [&] { AssetIndex::load(path, cfg); });
  return 0;
}
