// libFuzzer target: readObj on a raw_model.obj and the model.mtl beside it. The input is
// the OBJ, optionally followed by a line "#voxscene-fuzz-mtl" and the MTL (an OBJ whose
// mtllib names model.mtl then loads it). tinyobjloader is compiled into this build
// (tinyobjloader_impl.cpp) so its parser is instrumented too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "voxscene/io/obj_io.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string kMarker = "\n#voxscene-fuzz-mtl\n";
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = bytes.find(kMarker);
  const std::size_t obj_size = cut == std::string::npos ? size : cut + 1;
  const std::size_t mtl_at = cut == std::string::npos ? size : cut + kMarker.size();
  const auto obj = fuzz::writeInput("model/raw_model.obj", data, obj_size);
  fuzz::writeInput("model/model.mtl", data + mtl_at, size - mtl_at);
  fuzz::expectOnlyVoxsceneErrors("readObj", [&] {
    ObjReadReport report;
    readObj(obj, &report);
  });
  return 0;
}
