// libFuzzer target: the input as the prompt of a LayoutGPT scene ("Room Type: ...\nRoom
// Size: max length ...px, max width ...px"), read by the LayoutGPT adapter with a scale
// given, so the prompt's room size is parsed and used. Long runs of digits or spaces must
// be refused by name, never crash or take long.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/upstream_anchors.h"

using namespace voxscene;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quietLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string prompt(reinterpret_cast<const char*>(data), size);
  const Json scene = {{"query_id", 1},
                      {"prompt", prompt},
                      {"object_list", Json::array({Json::array({"double_bed", Json{{"length", 160}, {"width", 200}, {"height", 90},
                                                                               {"left", 10}, {"top", 10}, {"depth", 0},
                                                                               {"orientation", 0}}})})}};
  // Bytes that are no UTF-8 become U+FFFD in the file (the JSON parser refuses them
  // anyway); the prompt's parsing is what this target is for.
  const std::string text = Json::array({scene}).dump(-1, ' ', false, Json::error_handler_t::replace);
  const auto path = fuzz::writeInput("layoutgpt.json", reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  UpstreamOptions opt;
  opt.px_per_metre = 100.f;
  opt.room_type = "bedroom";
  fuzz::expectOnlyVoxsceneErrors("readUpstreamAnchors(layoutgpt prompt)",
                                 [&] { readUpstreamAnchors(path, AnchorFormat::kLayoutGpt, opt); });
  return 0;
}
