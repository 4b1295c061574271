// libFuzzer target: an anchors JSON file read in every format `generate --anchor-format`
// takes (native, atiss/diffuscene, physcene, layoutgpt, m3dlayout), once as the file
// alone and once with what the command line may add (--room-type, --room-size,
// --px-per-metre), so both the "file names it" and the "user gives it" paths run.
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
  const auto path = fuzz::writeInput("anchors.json", data, size);
  UpstreamOptions from_cli;
  from_cli.room_type = "bedroom";
  from_cli.px_per_metre = 100.f;
  from_cli.floor = {{-3.f, -2.f}, {3.f, -2.f}, {3.f, 2.f}, {-3.f, 2.f}};
  for (const AnchorFormat fmt : {AnchorFormat::kNative, AnchorFormat::kAtiss, AnchorFormat::kPhyScene,
                                 AnchorFormat::kLayoutGpt, AnchorFormat::kM3dLayout})
    for (const UpstreamOptions* opt : {static_cast<const UpstreamOptions*>(nullptr),
                                       static_cast<const UpstreamOptions*>(&from_cli)})
      fuzz::expectOnlyVoxsceneErrors("readUpstreamAnchors(json)", [&] {
        if (opt)
          readUpstreamAnchors(path, fmt, *opt);
        else
          readUpstreamAnchors(path, fmt);
      });
  return 0;
}
