#include "voxscene/eval/evaluate.h"

#include <map>
#include <memory>
#include <set>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/eval/geometry_metrics.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/util/progress.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

std::vector<fs::path> listResultFolders(const fs::path& root) {
  if (fs::is_regular_file(root / "objects.json")) return {root};
  std::vector<fs::path> out;
  if (fs::is_directory(root))
    for (const auto& e : fs::directory_iterator(root))
      if (e.is_directory() && fs::is_regular_file(e.path() / "objects.json")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw IoError(root.string() + ": no result folder (no objects.json here or one level down)");
  return out;
}

// Meshes are shared by many scenes: read each asset once.
class MeshCache {
 public:
  std::shared_ptr<const Mesh> get(const fs::path& p) {
    auto it = cache_.find(p);
    if (it != cache_.end()) return it->second;
    auto m = std::make_shared<const Mesh>(readObj(p));
    cache_.emplace(p, m);
    return m;
  }

 private:
  std::map<fs::path, std::shared_ptr<const Mesh>> cache_;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

Json EvaluateResult::toJson() const {
  Json sc = Json::array();
  for (const auto& s : scenes) {
    Json j = {{"scene_id", s.scene_id}, {"room_type", s.room_type}, {"objects", s.objects},
              {"placed", s.placed},     {"evaluated", s.evaluated}, {"I_p", s.I_p},
              {"OR", s.OR}};
    if (s.room_type != "shelf") {
      j["R_o"] = s.R_o;
      j["R_vo"] = s.R_vo;
    }
    sc.push_back(j);
  }
  return {{"scenes", sc}, {"summary", summary}};
}

EvaluateResult evaluateResults(const EvaluateOptions& opt) {
  const auto folders = listResultFolders(opt.results);
  MeshCache meshes;
  EvaluateResult res;
  std::map<std::string, std::set<std::string>> models_per_class;
  std::map<std::string, int> instances_per_class;
  int failed = 0;
  Progress progress("evaluate", folders.size());
  for (const auto& folder : folders) {
    progress.step();
    const fs::path objects_json = folder / "objects.json";
    try {
      const ResultScene scene = readResultObjects(objects_json);
      const bool shelf = scene.room_type == "shelf";
      const float pitch = opt.pitch > 0.f ? opt.pitch : (shelf ? 0.012f : 0.02f);
      SceneMetrics m;
      m.scene_id = scene.scene_id;
      m.room_type = scene.room_type;
      m.objects = static_cast<int>(scene.objects.size());
      std::vector<Mesh> placed;
      for (const auto& o : scene.objects) {
        if (o.status != ResultStatus::kPlaced) continue;
        ++m.placed;
        if (!o.asset || !o.matrix) continue;
        Mesh mesh = *meshes.get(resolveResultPath(objects_json, o.asset->path));
        mesh.transform(*o.matrix);
        placed.push_back(std::move(mesh));
        models_per_class[o.category].insert(o.asset->model_id);
        ++instances_per_class[o.category];
      }
      m.evaluated = static_cast<int>(placed.size());
      if (m.evaluated < m.placed)
        spdlog::warn("{}: {} placed objects have no retrieved asset and are not evaluated", scene.scene_id,
                     m.placed - m.evaluated);
      const auto solids = solidVoxelSets(placed, pitch, opt.threads);
      const CollisionMetrics c = collisionMetrics(solids);
      m.I_p = 1e3 * c.I_p;
      m.OR = 1e3 * c.OR;
      if (!shelf && !scene.floor.empty()) {
        const FloorMetrics f = floorMetrics(solids, Lattice{pitch, glm::vec3(0.f)}, normalisePolygon(scene.floor), opt.eta);
        m.R_o = f.R_o;
        m.R_vo = f.R_vo;
      }
      res.scenes.push_back(m);
    } catch (const Error& e) {
      spdlog::error("{}: {}", folder.string(), e.what());
      ++failed;
    }
  }
  progress.done();

  std::vector<double> ip, orr, ro, rvo;
  for (const auto& s : res.scenes) {
    ip.push_back(s.I_p);
    orr.push_back(s.OR);
    if (s.room_type != "shelf") {
      ro.push_back(s.R_o);
      rvo.push_back(s.R_vo);
    }
  }
  std::size_t unique = 0, total = 0;
  for (const auto& [cls, models] : models_per_class) unique += models.size();
  for (const auto& [cls, n] : instances_per_class) total += static_cast<std::size_t>(n);
  res.summary = {{"scenes", res.scenes.size()},
                 {"failed", failed},
                 {"I_p", mean(ip)},
                 {"OR", mean(orr)},
                 {"CD", total ? static_cast<double>(unique) / static_cast<double>(total) : 0.0},
                 {"units", "I_p and OR x 10^3 (mean over scenes); R_o, R_vo fractions (mean over scenes)"}};
  if (!ro.empty()) {
    res.summary["R_o"] = mean(ro);
    res.summary["R_vo"] = mean(rvo);
  }
  return res;
}

}  // namespace voxscene
