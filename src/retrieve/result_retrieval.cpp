#include "voxscene/retrieve/result_retrieval.h"

#include <chrono>

#include "retrieve/scene_placement.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/io/scene_export.h"
#include "voxscene/util/failpoint.h"
#include "voxscene/voxel/vdb_io.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The anchor the object was generated from: `anchor_inside` where generation moved the
// file's anchor inside the floor, else `anchor` (docs/formats.md §5).
Box generatedAnchor(const Json& o, const std::string& where) {
  if (o.contains("anchor_inside") && !o["anchor_inside"].is_null())
    return boxFromJson(o["anchor_inside"], where + ".anchor_inside");
  return boxFromJson(requireKey(o, "anchor", where), where + ".anchor");
}

}  // namespace

ResultRetrievalStats& ResultRetrievalStats::operator+=(const ResultRetrievalStats& o) {
  objects += o.objects;
  placed += o.placed;
  retrieved += o.retrieved;
  fallbacks += o.fallbacks;
  no_model += o.no_model;
  clustered += o.clustered;
  gt_known += o.gt_known;
  gt_top1 += o.gt_top1;
  ms_query += o.ms_query;
  ms_retrieve += o.ms_retrieve;
  ms_fit += o.ms_fit;
  ms_settle += o.ms_settle;
  return *this;
}

namespace {

// objects.json's "provenance.retrieve": the binary, every option, the index retrieved from.
Json retrievalRecord(const RetrieveOptions& opt, const AssetIndex& index) {
  Json record = retrieveOptionsRecord(opt);
  record["voxscene"] = VOXSCENE_VERSION;
  record["index"] = {{"cad", index.futureRoot().string()},
                     {"models", index.assets().size()},
                     {"key", index.key()},
                     {"model_info_hash", index.modelInfoHash()}};
  return record;
}

}  // namespace

ResultRetrievalStats retrieveResultFolder(const fs::path& dir, const AssetIndex& index, const ProjectConfig& cfg,
                                          const RetrieveOptions& opt) {
  const fs::path objects_path = dir / "objects.json";
  const fs::path layout_path = dir / "layout.vdb";
  if (!fs::exists(objects_path)) throw IoError(objects_path.string() + ": no such file (not a result folder?)");
  // The stages the folder had done, kept in the manifest written last (result_manifest.h).
  const ManifestCheck before = verifyResultManifest(dir);
  std::vector<std::string> stages = before.ok ? before.stages : std::vector<std::string>{};
  Json j = readJsonFile(objects_path);
  const std::string w = objects_path.string();
  // Validation (docs/formats.md §5); the JSON itself is edited below, the scene's floor
  // and structure serve the passes at the CAD solids.
  const ResultScene scene = resultSceneFromJson(j, w);
  if (requireString(j, "format", w) != "voxscene-result")
    throw FormatError(w + ": format is '" + j["format"].get<std::string>() + "', expected voxscene-result");
  const std::string room_type = requireString(j, "room_type", w);
  Json& objs = const_cast<Json&>(requireKey(j, "objects", w));
  if (!objs.is_array()) throw FormatError(w + ".objects: expected an array");

  ResultRetrievalStats st;
  st.objects = static_cast<int>(objs.size());
  // The objects to place and their query shapes.
  std::vector<std::size_t> which;
  std::vector<RetrievalObject> queries;
  std::vector<Box> anchors;  // each placed object's generated anchor
  InstanceGrid grid;
  bool grid_read = false;
  const auto t_query = Clock::now();
  double ms_io = 0;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const Json& o = objs[i];
    const std::string wo = w + ".objects[" + std::to_string(i) + "]";
    if (requireString(o, "status", wo) != "placed") continue;
    RetrievalObject q;
    q.category = requireString(o, "category", wo);
    const Box anchor = generatedAnchor(o, wo);
    anchors.push_back(anchor);
    q.box = (opt.method == RetrievalMethod::kSize || !o.contains("box")) ? anchor : boxFromJson(o["box"], wo + ".box");
    if (opt.method == RetrievalMethod::kChamfer) {
      if (!grid_read) {
        const auto t_io = Clock::now();
        if (!fs::exists(layout_path))
          throw IoError(layout_path.string() + ": no such file (the result folder has no voxels)");
        grid = readInstanceGridVdb(layout_path);
        grid_read = true;
        ms_io += msSince(t_io);
      }
      const Json& idx = requireKey(o, "index", wo);
      if (!idx.is_number_integer()) throw FormatError(wo + ".index: expected an integer");
      q.shape = queryShapeFromGrid(grid, idx.get<int>() + 1, q.box, cfg.retrieve.asset_resolution);
    }
    which.push_back(i);
    queries.push_back(std::move(q));
  }
  st.placed = static_cast<int>(which.size());
  st.ms_query = msSince(t_query) - ms_io;

  const auto t_ret = Clock::now();
  const Retriever retriever(index, room_type, cfg.retrieve);
  std::vector<Placement> placed = retriever.retrieve(queries, opt);
  st.ms_retrieve = msSince(t_ret);

  // The passes at the CAD solids (scene_placement.h).
  std::vector<std::int32_t> ids(placed.size(), 0);  // instance ids in the layout grid
  for (std::size_t n = 0; n < placed.size(); ++n) ids[n] = objs[which[n]]["index"].get<int>() + 1;
  ScenePlacement passes(index, cfg, opt, scene, dir, grid, queries, anchors, std::move(ids), placed);
  if (opt.method == RetrievalMethod::kChamfer && opt.fit_to_voxels && grid_read) {
    const auto t_fit = Clock::now();
    passes.fit();
    st.ms_fit = msSince(t_fit);
  }
  if (opt.settle && (opt.method == RetrievalMethod::kChamfer || opt.settle_size)) {
    const auto t_settle = Clock::now();
    passes.settle();
    if (opt.last_resort) passes.lastResort();
    st.ms_settle = msSince(t_settle);
  }
  const auto& fits = passes.fits();
  const auto& settled = passes.settled();

  for (std::size_t n = 0; n < which.size(); ++n) {
    Json& o = objs[which[n]];
    const Placement& p = placed[n];
    if (p.asset < 0) {
      // A placed object must have a mesh downstream: without one it is rejected.
      ++st.no_model;
      o.erase("asset");
      o.erase("matrix");
      o.erase("fit");
      o.erase("settle");
      o["status"] = "rejected";
      o["reason"] = "retrieve: the index has no model of class '" + o["category"].get<std::string>() +
                    "' or of a related class for room type " + room_type;
      continue;
    }
    const IndexedAsset& a = index.assets()[p.asset];
    if (!fs::exists(a.obj_path))
      throw IoError(a.obj_path.string() + ": the mesh of asset " + a.model_id + " is gone (rebuild the index)");
    ++st.retrieved;
    st.fallbacks += p.fallback;
    st.clustered += (!p.top.empty() && p.top[0].asset != p.asset);
    o["asset"] = {{"model_id", a.model_id}, {"path", a.obj_path.string()}, {"score", p.score}};
    if (!p.model_class.empty()) o["asset"]["category"] = p.model_class;  // a model of a related class
    o["matrix"] = matrixToJson(p.matrix);
    if (fits[n]) {
      o["fit"] = {{"iou", fits[n]->iou},
                  {"initial_iou", fits[n]->initial_iou},
                  {"placement", toString(fits[n]->placement)},
                  {"box", boxToJson(fits[n]->box)}};
      if (fits[n]->shrink != glm::vec3(1.f))
        o["fit"]["shrink"] = {fits[n]->shrink.x, fits[n]->shrink.y, fits[n]->shrink.z};
      if (fits[n]->move != glm::vec3(0.f)) o["fit"]["move"] = {fits[n]->move.x, fits[n]->move.y, fits[n]->move.z};
    } else {
      o.erase("fit");
    }
    if (settled[n]) {
      const SettleMove& m = *settled[n];
      o["settle"] = {{"translation", {m.translation.x, m.translation.y, m.translation.z}},
                     {"scale", {m.scale.x, m.scale.y, m.scale.z}},
                     {"yaw", m.yaw},
                     {"conflicts_before", m.cost_before},
                     {"conflicts_after", m.cost_after}};
    } else {
      o.erase("settle");
    }
    if (o.contains("gt_model_id") && o["gt_model_id"].is_string()) {
      ++st.gt_known;
      st.gt_top1 += o["gt_model_id"].get<std::string>() == a.model_id;
    }
  }
  if (!passes.anchorTrust().is_null())
    j["anchor_trust"] = passes.anchorTrust();
  else
    j.erase("anchor_trust");
  // How this retrieval was made, beside generate's record (docs/formats.md §5).
  if (!j.contains("provenance") || !j["provenance"].is_object()) j["provenance"] = Json::object();
  j["provenance"]["retrieve"] = retrievalRecord(opt, index);
  resultSceneFromJson(j, w);
  writeJsonFileAtomic(objects_path, j);
  failpoint("retrieve-after-objects");
  if (opt.export_glb) exportSceneGlb(dir);
  failpoint("retrieve-before-manifest");
  stages.push_back(kStageRetrieved);
  writeResultManifest(dir, stages);
  return st;
}

int gtResultFromRoomFolder(const fs::path& room_dir, const fs::path& out, const AnchorScene* anchors) {
  const fs::path side = room_dir / "objects.json";
  const fs::path grid = room_dir / "grid.vdb";
  if (!fs::exists(side)) throw IoError(side.string() + ": no such file (not a `voxscene voxelize` room folder?)");
  if (!fs::exists(grid)) throw IoError(grid.string() + ": no such file (not a `voxscene voxelize` room folder?)");
  const Json s = readJsonFile(side);
  const std::string w = side.string();
  if (requireString(s, "format", w) != "voxscene-room-grid")
    throw FormatError(w + ": format is not voxscene-room-grid");
  Json objects = Json::array();
  const Json& in = requireKey(s, "objects", w);
  if (anchors && anchors->objects.size() != in.size())
    throw FormatError(w + ": " + std::to_string(in.size()) + " objects, but the anchors of scene " + anchors->scene_id +
                      " have " + std::to_string(anchors->objects.size()));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Json& o = in[i];
    const std::string wo = w + ".objects[" + std::to_string(i) + "]";
    const Json& box = requireKey(o, "box", wo);
    boxFromJson(box, wo + ".box");  // validates
    const std::size_t voxels = requireKey(o, "voxels", wo).get<std::size_t>();
    const std::string category = requireString(o, "category", wo);
    Json anchor = box;
    if (anchors) {
      const Box& a = anchors->objects[i];
      if (a.category != category)
        throw FormatError(wo + ": category " + category + ", but anchor objects[" + std::to_string(i) + "] of scene " +
                          anchors->scene_id + " is " + a.category);
      anchor = boxToJson(a);
    }
    Json r = {{"index", requireKey(o, "index", wo)},
              {"category", category},
              {"anchor", anchor},
              {"status", voxels > 0 ? "placed" : "empty"},
              {"voxels", voxels},
              {"box", box},
              {"gt_model_id", requireString(o, "model_id", wo)}};
    if (voxels == 0) r["reason"] = "no voxel in the ground-truth grid";
    objects.push_back(r);
  }
  // The anchors' fixed geometry (a shelf's body): the room folder has none to give.
  Json structure = Json::array();
  if (anchors)
    for (const auto& st : anchors->structure) {
      Json js = boxToJson(st.box);
      js["category"] = st.category;
      js["mesh"] = st.mesh;
      structure.push_back(std::move(js));
    }
  const Json result = {{"format", "voxscene-result"},
                       {"version", 1},
                       {"scene_id", requireString(s, "scene_id", w)},
                       {"room_type", requireString(s, "room_type", w)},
                       {"voxel_size", requireKey(s, "voxel_size", w)},
                       {"floor", requireKey(s, "floor", w)},
                       {"height", requireKey(s, "height", w)},
                       {"structure", structure},
                       {"objects", objects}};
  writeFolderAtomically(out, [&](const fs::path& tmp) {
    fs::copy_file(grid, tmp / "layout.vdb");
    writeJsonFileAtomic(tmp / "objects.json", result);
    writeResultManifest(tmp, {kStageGenerated});
  });
  return static_cast<int>(objects.size());
}

Json toJson(const ResultRetrievalStats& s) {
  Json j = {{"objects", s.objects},
            {"placed", s.placed},
            {"retrieved", s.retrieved},
            {"fallbacks", s.fallbacks},
            {"no_model", s.no_model},
            {"clustered", s.clustered},
            {"ms_per_object", s.placed ? (s.ms_query + s.ms_retrieve + s.ms_fit + s.ms_settle) / s.placed : 0.0},
            {"ms_query_per_object", s.placed ? s.ms_query / s.placed : 0.0},
            {"ms_rank_per_object", s.placed ? s.ms_retrieve / s.placed : 0.0},
            {"ms_fit_per_object", s.placed ? s.ms_fit / s.placed : 0.0},
            {"ms_settle_per_object", s.placed ? s.ms_settle / s.placed : 0.0}};
  if (s.gt_known) {
    j["gt_known"] = s.gt_known;
    j["gt_top1"] = s.gt_top1;
    j["gt_top1_rate"] = static_cast<double>(s.gt_top1) / s.gt_known;
  }
  return j;
}

}  // namespace voxscene
