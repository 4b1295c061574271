// `voxscene retrieve`: CAD models for the placed objects of result folders.
// `voxscene gt-result`: a `voxelize` room folder as a result folder (ground truth), so
// retrieval can be measured before `generate` exists.
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/json_io.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/result_retrieval.h"
#include "voxscene/util/progress.h"

namespace voxscene::cli {
namespace fs = std::filesystem;
namespace {

// `dir` itself when it is a `voxelize` room folder (grid.vdb), else its sub-folders that
// are (sorted).
std::vector<fs::path> roomFolders(const fs::path& dir) {
  if (fs::exists(dir / "grid.vdb")) return {dir};
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && fs::exists(e.path() / "grid.vdb")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw IoError(dir.string() + ": no grid.vdb in it or in its sub-folders (not `voxelize` rooms)");
  return out;
}

}  // namespace
Action setupRetrieve(CLI::App& sub, const CommonOptions& common) {
  struct Args {
    std::string result, index, method = "chamfer", distance = "edt";
    bool no_style_cluster = false;
    bool no_glb = false;
    bool collision_aware = false;
    bool settle = false;
    RetrieveOptions placement;  // the flags of addPlacementOptions
    PlacementFlags flags;       // which option each flag sets
  };
  auto a = std::make_shared<Args>();
  sub.add_option("--result", a->result, "Result folder, or a folder of them")->required();
  sub.add_option("--index", a->index, "Asset index (voxscene assets index)")->required();
  PlacementFlags& f = a->flags;
  f.add(sub.add_option("--method", a->method, "chamfer (Soft Chamfer, the paper) | size (nearest half size)")
            ->check(CLI::IsMember({"chamfer", "size"})),
        "method");
  f.add(sub.add_option("--distance", a->distance, "edt (distance transforms, default) | flann (kd-tree reference)")
            ->check(CLI::IsMember({"edt", "flann"})),
        "distance");
  f.add(sub.add_flag("--no-style-cluster", a->no_style_cluster, "Disable style clustering (ablation)"),
        "style_cluster");
  f.add(sub.add_flag("--no-glb", a->no_glb, "Do not write scene.glb"), "export_glb");
  f.add(sub.add_flag("--collision-aware", a->collision_aware,
                     "Among the top-k, take the model that collides least with what is already placed"),
        "collision_aware");
  addPlacementOptions(sub, a->placement, "", f);
  f.add(sub.add_flag("--settle", a->settle, "Settle the size method's placements too (off by default: the baseline)"),
        "settle_size");
  return [a, &common] {
    // Rewritten in place: the folders must be result folders (and writable) before the
    // index is loaded.
    guardOutput(a->result, OutputKind::kResults, {}, "--result");
    const ProjectConfig cfg = resolveConfig(common);
    const auto t0 = std::chrono::steady_clock::now();
    const AssetIndex index = AssetIndex::load(a->index, cfg);
    const double ms_load = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    spdlog::info("retrieve: index {} ({} models, K={}) loaded in {:.0f} ms", a->index, index.assets().size(),
                 index.resolution(), ms_load);
    RetrieveOptions opt = a->placement;
    opt.method = parseRetrievalMethod(a->method, "--method");
    opt.backend = parseDistanceBackend(a->distance, "--distance");
    opt.style_cluster = !a->no_style_cluster;
    opt.export_glb = !a->no_glb;
    opt.collision_aware = a->collision_aware;
    opt.settle_size = a->settle;
    applyConfigPlacement(common, a->flags, opt);  // the --config file's, where no flag says
    ResultRetrievalStats total;
    const auto dirs = findResultFolders(a->result);
    // A bad folder does not stop the batch: every good one is done, the bad ones are
    // listed at the end (exit 1). Each folder is rewritten atomically or not at all.
    std::vector<std::string> failed;
    Progress progress("retrieve scenes", dirs.size(), 5.0);
    for (const auto& d : dirs) {
      try {
        total += retrieveResultFolder(d, index, cfg, opt);
      } catch (const Error& e) {
        spdlog::error("retrieve: {}", e.what());
        failed.push_back(d.string());
      }
      progress.step();
    }
    progress.done();
    Json j = toJson(total);
    j["folders"] = dirs.size();
    j["method"] = a->method;
    j["distance"] = a->distance;
    j["style_cluster"] = opt.style_cluster;
    j["index_load_ms"] = ms_load;
    j["failed"] = failed;
    std::cout << j.dump() << "\n";
    if (!failed.empty())
      throw Error("retrieve: " + std::to_string(failed.size()) + " of " + std::to_string(dirs.size()) +
                  " result folders failed and were left as they were: " + failed.front() +
                  (failed.size() > 1 ? " and " + std::to_string(failed.size() - 1) + " more (listed above)" : ""));
  };
}

Action setupGtResult(CLI::App& sub, const CommonOptions&) {
  struct Args {
    std::string grid, out, anchors;
  };
  auto a = std::make_shared<Args>();
  sub.add_option("--grid", a->grid, "A `voxscene voxelize` room folder, or its output folder of rooms")->required();
  sub.add_option("--out", a->out, "Result folder (or a folder of them, one per room)")->required();
  sub.add_option("--anchors", a->anchors,
                 "Anchors file (e.g. synth's anchors/jitter.json): noisy anchors instead of the GT boxes")
      ->check(CLI::ExistingFile);
  return [a] {
    guardOutput(a->out, OutputKind::kResults, {a->grid, a->anchors});
    const auto rooms = roomFolders(a->grid);
    std::map<std::string, AnchorScene> anchors;
    if (!a->anchors.empty())
      for (auto& s : readAnchors(a->anchors)) anchors.emplace(s.scene_id, std::move(s));
    int objects = 0;
    const bool single = rooms.size() == 1 && rooms[0] == fs::path(a->grid);
    for (const auto& r : rooms) {
      const AnchorScene* scene = nullptr;
      if (!a->anchors.empty()) {
        const std::string id = readJsonFile(r / "objects.json").at("scene_id").get<std::string>();
        auto it = anchors.find(id);
        if (it == anchors.end()) throw FormatError(a->anchors + ": no scene " + id + " (room " + r.string() + ")");
        scene = &it->second;
      }
      objects += gtResultFromRoomFolder(r, single ? fs::path(a->out) : a->out / r.filename(), scene);
    }
    std::cout << Json{{"out", a->out}, {"results", rooms.size()}, {"objects", objects}}.dump() << "\n";
  };
}

}  // namespace voxscene::cli
