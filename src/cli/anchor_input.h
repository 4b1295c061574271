// The flags of an anchors input in any planner's format, shared by the commands that
// read one (generate, solve-boxes): --anchors, --anchor-format, and the room a file may
// leave out (--room-type, --room-size, --height, --px-per-metre).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "voxscene/io/anchors.h"
#include "voxscene/io/upstream_anchors.h"

namespace voxscene::cli {

struct AnchorInputFlags {
  std::filesystem::path anchors;
  std::string format = "native";
  std::vector<float> room_size;  // W D, metres
  std::filesystem::path floors;  // {"<scene_id>": [[x, z], ...]}, metres
  std::string unknown_category = "drop";
  UpstreamOptions upstream;
};

void addAnchorInputFlags(CLI::App& sub, AnchorInputFlags& flags);

// The scenes of --anchors, validated (io/upstream_anchors.h).
std::vector<AnchorScene> readAnchorInput(AnchorInputFlags& flags);

}  // namespace voxscene::cli
