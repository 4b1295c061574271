// libFuzzer target: a file read as a result folder's layout.vdb (an instance grid) and as
// voxelize-mesh's occupancy grid. The structure check must refuse truncated and crafted
// files before OpenVDB allocates what their bytes claim.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "voxscene/util/limits.h"
#include "voxscene/voxel/vdb_io.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  resourceLimits().max_memory_gb = 0.25;  // under the fuzzer's allocation limit
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::writeInput("layout.vdb", data, size);
  fuzz::expectOnlyVoxsceneErrors("readInstanceGridVdb", [&] { readInstanceGridVdb(path); });
  fuzz::expectOnlyVoxsceneErrors("readOccupancyVdb", [&] { readOccupancyVdb(path); });
  return 0;
}
