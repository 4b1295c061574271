// libFuzzer target: one .npy member of an otherwise valid .npz scene (npz_scene.h).
// Byte 0 picks the member replaced and the format read (member = b % M, format =
// b / M % 3 of atiss, physcene, m3dlayout); the rest is that member's bytes. The .npy
// parser (header dict, dtypes, shapes) and the array-scene checks behind it get every
// mutation, where fuzz_npz spends most of them on the zip container.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "npz_scene.h"
#include "voxscene/io/upstream_anchors.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const fuzz::NpzMembers base = fuzz::validBedroomMembers();
  const std::size_t m = data[0] % base.size();
  const AnchorFormat formats[3] = {AnchorFormat::kAtiss, AnchorFormat::kPhyScene, AnchorFormat::kM3dLayout};
  const AnchorFormat fmt = formats[data[0] / base.size() % 3];
  fuzz::NpzMembers members = base;
  members[m].second.assign(reinterpret_cast<const char*>(data + 1), size - 1);
  const auto path = fuzz::scratchDir() / "member.npz";
  fuzz::writeNpz(path, members);
  fuzz::expectOnlyVoxsceneErrors("readUpstreamAnchors(npy member)", [&] { readUpstreamAnchors(path, fmt); });
  return 0;
}
