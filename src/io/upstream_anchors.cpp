#include "voxscene/io/upstream_anchors.h"

#include <set>

#include "io/upstream/upstream.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"

namespace voxscene {
namespace fs = std::filesystem;

AnchorFormat parseAnchorFormat(const std::string& name, const std::string& where) {
  const std::string n = asciiLower(name);
  if (n == "native") return AnchorFormat::kNative;
  if (n == "atiss" || n == "diffuscene") return AnchorFormat::kAtiss;
  if (n == "physcene") return AnchorFormat::kPhyScene;
  if (n == "layoutgpt") return AnchorFormat::kLayoutGpt;
  if (n == "m3dlayout") return AnchorFormat::kM3dLayout;
  throw ConfigError(where + ": unknown format '" + name +
                    "'; expected one of native, atiss, diffuscene, physcene, layoutgpt, m3dlayout");
}

std::string anchorFormatName(AnchorFormat fmt) {
  switch (fmt) {
    case AnchorFormat::kNative:
      return "native";
    case AnchorFormat::kAtiss:
      return "atiss";
    case AnchorFormat::kPhyScene:
      return "physcene";
    case AnchorFormat::kLayoutGpt:
      return "layoutgpt";
    case AnchorFormat::kM3dLayout:
      return "m3dlayout";
  }
  return "?";
}

std::vector<AnchorScene> readUpstreamAnchors(const fs::path& file, AnchorFormat fmt, const UpstreamOptions& opt) {
  if (fmt == AnchorFormat::kNative) return readAnchors(file);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw IoError(file.string() + ": no such file");
  upstream::Context ctx{file.string(), fmt, &opt, {}};
  const std::string stem = file.stem().string();
  std::vector<AnchorScene> out;
  auto append = [&](std::vector<AnchorScene> v) {
    for (auto& s : v) out.push_back(std::move(s));
  };

  if (asciiLower(file.extension().string()) == ".npz") {
    if (fmt == AnchorFormat::kLayoutGpt) throw FormatError(ctx.origin + ": LayoutGPT object lists are JSON, not .npz");
    append(upstream::arrayScenes(ctx, upstream::readNpz(file), 0, stem));
  } else {
    const Json j = readJsonFile(file);
    try {
      const std::vector<Json> scenes = upstream::jsonScenes(j, ctx.origin);
      for (std::size_t k = 0; k < scenes.size(); ++k) {
        if (fmt == AnchorFormat::kLayoutGpt) {
          out.push_back(upstream::layoutGptScene(ctx, scenes[k], k, stem));
        } else {
          append(upstream::arrayScenes(
              ctx, upstream::fieldsFromJson(scenes[k], ctx.origin + ": scene " + std::to_string(k)), k, stem));
        }
      }
    } catch (const Json::exception& e) {
      throw FormatError(ctx.origin + ": " + e.what());
    }
  }
  // Scene ids name output folders: they must be unique.
  std::set<std::string> ids;
  for (const auto& s : out)
    if (!ids.insert(s.scene_id).second) throw FormatError(ctx.origin + ": scene_id '" + s.scene_id + "' appears twice");
  return out;
}

}  // namespace voxscene
