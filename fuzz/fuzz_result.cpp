// libFuzzer target: a result folder's objects.json (readResultObjects: JSON syntax,
// every field of docs/formats.md §5, floors, boxes, assets and matrices).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "voxscene/io/result_folder.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto json = fuzz::writeInput("scene-0/objects.json", data, size);
  fuzz::expectOnlyVoxsceneErrors("readResultObjects", [&] { readResultObjects(json.parent_path()); });
  return 0;
}
