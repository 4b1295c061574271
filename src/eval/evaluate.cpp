#include "voxscene/eval/evaluate.h"

#include <cmath>
#include <map>
#include <memory>
#include <set>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/eval/distribution_metrics.h"
#include "voxscene/eval/geometry_metrics.h"
#include "voxscene/io/future_db.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/config.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/util/progress.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The box a retrieved model was fitted into (the inverse of boxFitMatrix): its raw
// bounds' centre through the matrix, half extents scaled by the matrix's axes. This is
// the box the placed CAD model stands for, whatever the result's `box` says (gt-result
// --anchors keeps the true box there while size retrieval fits the model to the anchor).
Box fittedBox(const glm::mat4& m, const Aabb& raw, const std::string& category) {
  Box b;
  b.category = category;
  const glm::vec3 half = 0.5f * (raw.hi - raw.lo);
  b.position = glm::vec3(m * glm::vec4(0.5f * (raw.lo + raw.hi), 1.f));
  for (int k = 0; k < 3; ++k) b.size[k] = glm::length(glm::vec3(m[k])) * half[k];
  b.angle = std::atan2(-m[0].z, m[0].x);
  return b;
}

// The compared view of a scene's objects (gt_metrics.h); `meshes[k]` is the placed mesh
// of objects[`evaluated[k]`] and `raw[k]` its raw bounds.
std::vector<ComparedObject> comparedObjects(const ResultScene& scene, const std::vector<Mesh>& meshes,
                                            const std::vector<Aabb>& raw, const std::vector<std::size_t>& evaluated) {
  std::vector<ComparedObject> out;
  std::map<std::size_t, std::size_t> mesh_of;
  for (std::size_t k = 0; k < evaluated.size(); ++k) mesh_of[evaluated[k]] = k;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ResultObject& o = scene.objects[i];
    ComparedObject c;
    c.index = o.index;
    c.category = o.category;
    c.placed = o.status == ResultStatus::kPlaced;
    c.box = o.box;
    if (o.asset) c.model_id = o.asset->model_id;
    if (auto it = mesh_of.find(i); it != mesh_of.end()) {
      c.mesh = std::make_shared<const Mesh>(meshes[it->second]);
      c.box = fittedBox(*o.matrix, raw[it->second], o.category);
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

Json EvaluateResult::toJson() const {
  Json sc = Json::array();
  for (const auto& s : scenes) {
    Json j = {{"scene_id", s.scene_id}, {"room_type", s.room_type}, {"objects", s.objects},
              {"placed", s.placed},     {"evaluated", s.evaluated}, {"I_p", s.I_p},
              {"OR", s.OR},             {"R_o", s.R_o}};
    if (s.room_type == "shelf") {
      j["R_s"] = s.R_s;
      j["R_f"] = s.R_f;
      j["contained"] = s.contained;
      j["spilled"] = s.spilled;
    } else {
      j["R_vo"] = s.R_vo;
    }
    if (s.gt) j.update(s.gt->toJson(true));
    if (!s.llm_bundle.empty()) j["llm_bundle"] = s.llm_bundle;
    sc.push_back(j);
  }
  Json fails = Json::array();
  for (const auto& f : failures) fails.push_back({{"folder", f.folder}, {"stage", f.stage}, {"error", f.error}});
  return {{"scenes", sc}, {"failures", fails}, {"summary", summary}, {"provenance", provenance}};
}

namespace {

// What the scenes add up to across a run: the counts of the summary and the inputs of
// the distribution metrics.
struct RunTally {
  std::map<std::string, std::set<std::string>> models_per_class;  // for CD
  std::map<std::string, int> instances_per_class;
  int failed = 0, gt_missing = 0, gt_failed = 0, bundle_failed = 0;
  GtMetrics gt_total;
  std::vector<std::string> bundles;
  std::vector<fs::path> evaluated_folders, matched_gt;
};

// The placed CAD meshes of a scene in the room frame: meshes[k] is the object
// objects[k], raw_bounds[k] its mesh's bounds before its matrix.
struct PlacedMeshes {
  std::vector<Mesh> meshes;
  std::vector<Aabb> raw_bounds;
  std::vector<std::size_t> objects;
};

// Counts m.placed and m.evaluated; throws Error when nothing can be scored.
PlacedMeshes placedMeshes(const ResultScene& scene, const fs::path& objects_json, MeshCache& cache, SceneMetrics& m,
                          RunTally& tally) {
  PlacedMeshes p;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ResultObject& o = scene.objects[i];
    if (o.status != ResultStatus::kPlaced) continue;
    ++m.placed;
    if (!o.asset || !o.matrix) continue;
    Mesh mesh = *cache.get(resolveResultPath(objects_json, o.asset->path));
    p.raw_bounds.push_back(mesh.bounds());
    mesh.transform(*o.matrix);
    p.meshes.push_back(std::move(mesh));
    p.objects.push_back(i);
    tally.models_per_class[o.category].insert(o.asset->model_id);
    ++tally.instances_per_class[o.category];
  }
  m.evaluated = static_cast<int>(p.meshes.size());
  if (m.evaluated == 0)
    throw Error(m.placed ? "nothing to score: none of its " + std::to_string(m.placed) +
                               " placed objects has a retrieved model (run `voxscene retrieve`)"
                         : "nothing to score: no object of " + std::to_string(m.objects) + " was placed");
  if (m.evaluated < m.placed)
    spdlog::warn("{}: {} placed objects have no retrieved asset and are not evaluated", scene.scene_id,
                 m.placed - m.evaluated);
  return p;
}

// The paper's geometric metrics of one scene into `m`: collisions and the floor (rooms),
// the shelf's volume, boards and contained objects (shelves).
void geometricMetrics(const ResultScene& scene, const fs::path& objects_json, const std::vector<Mesh>& placed,
                      const std::vector<OccupancyGrid>& solids, const Lattice& lattice, const EvaluateOptions& opt,
                      SceneMetrics& m) {
  if (scene.room_type == "shelf") {
    const ShelfMetrics s =
        shelfMetrics(shelfGeometryFromResult(scene, objects_json), placed, solids, lattice, opt.shelf);
    m.I_p = 1e3 * s.I_p;
    m.OR = 1e3 * s.OR;
    m.R_o = s.R_o;
    m.R_s = s.R_s;
    m.R_f = s.R_f;
    m.contained = static_cast<int>(s.contained);
    for (const auto& v : s.verdicts) m.spilled += v.spill;
    return;
  }
  const CollisionMetrics c = collisionMetrics(solids);
  m.I_p = 1e3 * c.I_p;
  m.OR = 1e3 * c.OR;
  if (!scene.floor.empty()) {
    const FloorMetrics f = floorMetrics(solids, lattice, normalisePolygon(scene.floor), opt.eta);
    m.R_o = f.R_o;
    m.R_vo = f.R_vo;
  }
}

// Scores one result folder into res.scenes (or res.failures for its ground truth or
// bundle); throws Error where the scene itself cannot be scored.
void evaluateFolder(const fs::path& folder, const EvaluateOptions& opt, const std::map<std::string, fs::path>& gt,
                    const FutureDatabase* future, MeshCache& cache, EvaluateResult& res, RunTally& tally) {
  const fs::path objects_json = folder / "objects.json";
  const ResultScene scene = readResultObjects(objects_json);
  const bool shelf = scene.room_type == "shelf";
  const Lattice lattice{opt.pitch > 0.f ? opt.pitch : evaluationPitch(shelf), opt.lattice_origin};
  SceneMetrics m;
  m.scene_id = scene.scene_id;
  m.room_type = scene.room_type;
  m.objects = static_cast<int>(scene.objects.size());
  const PlacedMeshes placed = placedMeshes(scene, objects_json, cache, m, tally);
  const auto solids = solidVoxelSets(placed.meshes, lattice, opt.threads);
  geometricMetrics(scene, objects_json, placed.meshes, solids, lattice, opt, m);

  const auto gt_it = gt.find(scene.scene_id);
  if (!opt.gt.empty() && gt_it == gt.end()) {
    spdlog::warn("{}: no ground truth with scene_id {} in {}", objects_json.string(), scene.scene_id,
                 opt.gt.string());
    ++tally.gt_missing;
  } else if (!opt.gt.empty()) {
    try {
      const auto truth = readGtObjects(gt_it->second, future);
      m.gt = gtMetrics(comparedObjects(scene, placed.meshes, placed.raw_bounds, placed.objects), truth, lattice,
                       opt.threads, objects_json.string() + " vs " + gt_it->second.string());
      tally.gt_total += *m.gt;
    } catch (const Error& e) {
      spdlog::error("{}: ground truth: {}", folder.string(), e.what());
      res.failures.push_back({folder.string(), "ground truth", e.what()});
      ++tally.gt_failed;
    }
  }
  if (!opt.llm_bundle.empty() && shelf) {
    try {
      m.llm_bundle = writeLlmBundle(objects_json, opt.llm_bundle, opt.bundle).string();
      tally.bundles.push_back(scene.scene_id);
    } catch (const Error& e) {
      spdlog::error("{}: LLM bundle: {}", folder.string(), e.what());
      res.failures.push_back({folder.string(), "llm bundle", e.what()});
      ++tally.bundle_failed;
    }
  }
  res.scenes.push_back(std::move(m));
  tally.evaluated_folders.push_back(folder);
  if (gt_it != gt.end()) tally.matched_gt.push_back(gt_it->second.parent_path());  // its objects.json's folder
}

// The means over the scored scenes and the run's counts (metrics.json "summary").
Json summaryOf(const EvaluateResult& res, std::size_t found, const RunTally& tally, const EvaluateOptions& opt) {
  std::vector<double> ip, orr, ro, rvo, rs, rf;
  for (const auto& s : res.scenes) {
    ip.push_back(s.I_p);
    orr.push_back(s.OR);
    ro.push_back(s.R_o);
    if (s.room_type == "shelf") {
      rs.push_back(s.R_s);
      rf.push_back(s.R_f);
    } else {
      rvo.push_back(s.R_vo);
    }
  }
  if (!rs.empty() && !rvo.empty())
    spdlog::warn("evaluate: rooms and shelves in one run; summary R_o averages the floor-plan and the shelf version");
  std::size_t unique = 0, total = 0;
  for (const auto& [cls, models] : tally.models_per_class) unique += models.size();
  for (const auto& [cls, n] : tally.instances_per_class) total += static_cast<std::size_t>(n);
  // A mean over nothing is not a number: null, never the 0 of a perfect scene.
  auto meanOrNull = [](const std::vector<double>& v) { return v.empty() ? Json(nullptr) : Json(mean(v)); };
  int objects = 0, placed_objects = 0, evaluated_objects = 0;
  for (const auto& sm : res.scenes) objects += sm.objects, placed_objects += sm.placed, evaluated_objects += sm.evaluated;
  Json summary = {{"scenes", res.scenes.size()},
                  {"scenes_found", found},
                  {"failed", tally.failed},
                  {"objects", objects},
                  {"objects_placed", placed_objects},
                  {"objects_evaluated", evaluated_objects},
                  {"I_p", meanOrNull(ip)},
                  {"OR", meanOrNull(orr)},
                  {"R_o", meanOrNull(ro)},
                  {"CD", total ? Json(static_cast<double>(unique) / static_cast<double>(total)) : Json(nullptr)},
                  {"units",
                   "I_p and OR x 10^3 (shelves: over contained objects), R_o, R_vo, R_s, R_f fractions; means over "
                   "the `scenes` scored scenes (failed ones are listed in `failures` and left out), their "
                   "`objects_evaluated` placed objects with a model"}};
  if (!rvo.empty()) summary["R_vo"] = mean(rvo);
  if (!rs.empty()) {
    summary["R_s"] = mean(rs);
    summary["R_f"] = mean(rf);
  }
  if (!opt.gt.empty()) {
    summary.update(tally.gt_total.toJson(false));
    summary["gt_missing"] = tally.gt_missing;
    summary["gt_failed"] = tally.gt_failed;
    summary["gt_units"] =
        "gt_iou, gt_top1 fractions, gt_centre_error (L2 of box centres) and gt_size_error (mean per-axis |full "
        "extent difference|) metres; means over all compared objects";
  }
  if (!opt.llm_bundle.empty()) {
    summary["llm_bundles"] = tally.bundles.size();
    summary["llm_bundle_failed"] = tally.bundle_failed;
  }
  return summary;
}

// How the run was scored (metrics.json "provenance").
Json provenanceOf(const EvaluateOptions& opt) {
  const Json pitch = opt.pitch > 0.f ? Json(opt.pitch)
                                     : Json{{"rooms", evaluationPitch(false)}, {"shelves", evaluationPitch(true)}};
  return {{"voxscene", VOXSCENE_VERSION},
          {"results", opt.results.string()},
          {"pitch", pitch},
          {"lattice_origin", {opt.lattice_origin.x, opt.lattice_origin.y, opt.lattice_origin.z}},
          {"eta", opt.eta},
          {"shelf",
           {{"open_face_margin", opt.shelf.open_face_margin},
            {"other_face_margin", opt.shelf.other_face_margin},
            {"intrusion_margin", opt.shelf.intrusion_margin},
            {"float_tolerance", opt.shelf.float_tolerance}}},
          {"gt", opt.gt.string()},
          {"future", opt.future.string()},
          {"inception", opt.distribution.inception.string()},
          {"kid_subsets", opt.distribution.kid_subsets},
          {"kid_subset_size", opt.distribution.kid_subset_size}};
}

}  // namespace

EvaluateResult evaluateResults(const EvaluateOptions& opt) {
  const auto folders = findResultFolders(opt.results);
  std::map<std::string, fs::path> gt_folders;
  if (!opt.gt.empty()) gt_folders = indexGtFolders(opt.gt);
  std::optional<FutureDatabase> future;
  if (!opt.future.empty()) future.emplace(FutureDatabase::open(opt.future));
  MeshCache meshes;
  EvaluateResult res;
  RunTally tally;
  Progress progress("evaluate", folders.size());
  for (const auto& folder : folders) {
    progress.step();
    try {
      evaluateFolder(folder, opt, gt_folders, future ? &*future : nullptr, meshes, res, tally);
    } catch (const Error& e) {
      spdlog::error("{}: {}", folder.string(), e.what());
      res.failures.push_back({folder.string(), "scene", e.what()});
      ++tally.failed;
    }
  }
  progress.done();
  if (!opt.llm_bundle.empty()) writeLlmBundleIndex(opt.llm_bundle, tally.bundles);
  res.summary = summaryOf(res, folders.size(), tally, opt);
  if (!tally.matched_gt.empty() || !opt.distribution.inception.empty())
    res.summary.update(distributionMetrics(tally.evaluated_folders, tally.matched_gt, opt.distribution));
  res.provenance = provenanceOf(opt);
  return res;
}

}  // namespace voxscene
