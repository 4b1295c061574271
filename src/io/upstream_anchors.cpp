#include "voxscene/io/upstream_anchors.h"


#include "io/upstream/upstream.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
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
  if (n == "midiffusion") return AnchorFormat::kMiDiffusion;
  throw ConfigError(where + ": unknown format '" + name +
                    "'; expected one of native, atiss, diffuscene, physcene, layoutgpt, m3dlayout, midiffusion");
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
    case AnchorFormat::kMiDiffusion:
      return "midiffusion";
  }
  return "?";
}

UnknownCategory parseUnknownCategory(const std::string& name, const std::string& where) {
  const std::string n = asciiLower(name);
  if (n == "drop") return UnknownCategory::kDrop;
  if (n == "error") return UnknownCategory::kError;
  throw ConfigError(where + ": unknown policy '" + name + "'; expected drop or error");
}

std::map<std::string, Polygon2> readFloors(const fs::path& file) {
  const Json j = readJsonFile(file);
  const std::string w = file.string();
  if (!j.is_object()) throw FormatError(w + ": expected {\"<scene_id>\": [[x, z], ...], ...}");
  std::map<std::string, Polygon2> out;
  for (const auto& [id, pts] : j.items()) {
    const std::string where = w + ": " + id;
    // The scene's `floor` key, read as any file's: [V,2] (x, z), finite, normalised.
    const Polygon2 poly = *upstream::floorField({{"floor", upstream::arrayFromJson(pts, where)}}, where);
    if (poly.size() < 3)
      throw FormatError(where + ": expected at least 3 (x, z) vertices in metres, got " + std::to_string(poly.size()));
    out[id] = poly;
  }
  return out;
}

std::vector<AnchorScene> readUpstreamAnchors(const fs::path& file, AnchorFormat fmt, const UpstreamOptions& opt) {
  if (fmt == AnchorFormat::kNative) return readAnchors(file);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw IoError(file.string() + ": no such file");
  upstream::Context ctx{file.string(), fmt, &opt, {}, std::nullopt};
  const std::string stem = file.stem().string();
  std::vector<AnchorScene> out;
  auto append = [&](std::vector<AnchorScene> v) {
    for (auto& s : v) out.push_back(std::move(s));
  };

  const std::string ext = asciiLower(file.extension().string());
  if ((ext == ".pkl" || ext == ".pickle") != (fmt == AnchorFormat::kMiDiffusion))
    throw FormatError(ctx.origin + (fmt == AnchorFormat::kMiDiffusion
                                        ? ": MiDiffusion's results are a pickle (results.pkl, generate_results.py)"
                                        : ": a pickle is read as MiDiffusion's results.pkl (anchor format midiffusion)"));
  if (fmt == AnchorFormat::kMiDiffusion) {
    append(upstream::miDiffusionScenes(ctx, *parsePickle(readFileBytes(file), ctx.origin).root));
  } else if (ext == ".npy") {
    if (fmt != AnchorFormat::kAtiss)
      throw FormatError(ctx.origin + ": a .npy is read as ATISS / DiffuScene bbox_params_t (anchor format atiss)");
    append(upstream::boxParamScenes(ctx, parseNpy(readFileBytes(file), ctx.origin), stem));
  } else if (ext == ".npz") {
    if (fmt == AnchorFormat::kLayoutGpt) throw FormatError(ctx.origin + ": LayoutGPT object lists are JSON, not .npz");
    append(upstream::arrayScenes(ctx, upstream::readNpz(file), 0, stem));
  } else {
    const Json j = readJsonFile(file);
    try {
      const std::vector<Json> scenes = fmt == AnchorFormat::kM3dLayout && upstream::isM3dLayoutResults(j)
                                           ? upstream::m3dLayoutResultScenes(j, ctx.origin, stem)
                                           : upstream::jsonScenes(j, ctx.origin);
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
  requireUniqueSceneIds(out, ctx.origin);
  return out;
}

}  // namespace voxscene
