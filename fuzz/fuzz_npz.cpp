// libFuzzer target: a whole .npz file (zip container and .npy members, libzip) read as
// each array format (atiss, physcene, m3dlayout). fuzz_npy mutates one member inside a
// valid zip; this one also reaches the zip parsing and the member lookup.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "voxscene/io/upstream_anchors.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::writeInput("boxes.npz", data, size);
  UpstreamOptions opt;
  opt.floor = {{-3.f, -2.f}, {3.f, -2.f}, {3.f, 2.f}, {-3.f, 2.f}};
  for (const AnchorFormat fmt : {AnchorFormat::kAtiss, AnchorFormat::kPhyScene, AnchorFormat::kM3dLayout})
    fuzz::expectOnlyVoxsceneErrors("readUpstreamAnchors(npz)", [&] { readUpstreamAnchors(path, fmt, opt); });
  return 0;
}
