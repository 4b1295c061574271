#include "voxscene/eval/gt_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/eval/geometry_metrics.h"
#include "voxscene/eval/surface_chamfer.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

std::map<int, const ComparedObject*> byIndex(const std::vector<ComparedObject>& objs, const std::string& origin,
                                            const char* side) {
  std::map<int, const ComparedObject*> out;
  for (const auto& o : objs)
    if (!out.emplace(o.index, &o).second)
      throw FormatError(origin + ": " + side + " objects: index " + std::to_string(o.index) + " repeated");
  return out;
}

Json optionalJson(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

}  // namespace

Mesh boxMesh(const Box& box) {
  Mesh m;
  for (const auto& c : box.corners()) m.vertices.push_back(c);
  // Corner i has x = hi where bit 0 is set, y where bit 1, z where bit 2.
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : faces) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

std::map<std::string, fs::path> indexGtFolders(const fs::path& gt_root) {
  std::map<std::string, fs::path> out;
  for (const fs::path& folder : findResultFolders(gt_root)) {
    const fs::path f = folder / "objects.json";
    std::string id;
    try {
      const Json j = readJsonFile(f);
      const Json& v = requireKey(j, "scene_id", f.string());
      if (!v.is_string()) throw FormatError(f.string() + ": scene_id: expected a string");
      id = v.get<std::string>();
    } catch (const Error& e) {
      spdlog::error("{} (left out of the ground truth)", e.what());
      continue;
    }
    const auto [it, fresh] = out.emplace(id, f);
    if (!fresh) throw FormatError(f.string() + ": scene_id " + id + " also in " + it->second.string());
  }
  return out;
}

std::vector<ComparedObject> readGtObjects(const fs::path& objects_json, const FutureDatabase* future) {
  const Json j = readJsonFile(objects_json);
  const std::string where = objects_json.string();
  const ResultScene scene = resultSceneFromJson(j, where);
  const Json& raw = j.at("objects");  // validated above
  std::map<fs::path, std::shared_ptr<const Mesh>> cache;
  std::vector<ComparedObject> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ResultObject& o = scene.objects[i];
    const std::string wo = where + ": objects[" + std::to_string(i) + "]";
    ComparedObject c;
    c.index = o.index;
    c.category = o.category;
    c.placed = o.status == ResultStatus::kPlaced;
    c.box = o.box;
    std::optional<std::string> gt_id;
    if (raw[i].contains("gt_model_id")) {
      if (!raw[i]["gt_model_id"].is_string()) throw FormatError(wo + ".gt_model_id: expected a string");
      gt_id = raw[i]["gt_model_id"].get<std::string>();
    }
    c.model_id = gt_id ? gt_id : (o.asset ? std::optional<std::string>(o.asset->model_id) : std::nullopt);
    // 1. The folder's own asset, when it is the true model.
    if (o.asset && o.matrix && (!gt_id || *gt_id == o.asset->model_id)) {
      const fs::path p = resolveResultPath(objects_json, o.asset->path);
      auto it = cache.find(p);
      if (it == cache.end()) it = cache.emplace(p, std::make_shared<const Mesh>(readObj(p))).first;
      auto m = std::make_shared<Mesh>(*it->second);
      m->transform(*o.matrix);
      c.mesh = m;
    } else if (future && c.model_id && c.box) {
      // 2. The true model from the CAD folder, fitted to the true box.
      if (future->find(*c.model_id)) {
        auto m = std::make_shared<Mesh>(*future->loadMesh(*c.model_id));
        m->transform(boxFitMatrix(m->bounds(), *c.box));
        c.mesh = m;
      } else {
        spdlog::warn("{}: true model {} is not in {}; comparing with its box", wo, *c.model_id,
                     future->root().string());
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::optional<double> GtMetrics::iou() const {
  return iou_n ? std::optional<double>(iou_sum / static_cast<double>(iou_n)) : std::nullopt;
}
std::optional<double> GtMetrics::top1() const {
  return top1_n ? std::optional<double>(static_cast<double>(top1_hits) / static_cast<double>(top1_n)) : std::nullopt;
}
std::optional<double> GtMetrics::chamfer() const {
  return chamfer_n ? std::optional<double>(chamfer_sum / static_cast<double>(chamfer_n)) : std::nullopt;
}
std::optional<double> GtMetrics::centreError() const {
  return box_n ? std::optional<double>(centre_sum / static_cast<double>(box_n)) : std::nullopt;
}
std::optional<double> GtMetrics::sizeError() const {
  return box_n ? std::optional<double>(size_sum / static_cast<double>(box_n)) : std::nullopt;
}

namespace {

// The q-quantile (0..1) of `v` by linear interpolation; v must not be empty.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Json spread(const std::vector<double>& v) {
  return {quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75)};
}

}  // namespace

std::optional<double> GtMetrics::centreErrorMedian() const {
  if (box_records.empty()) return std::nullopt;
  std::vector<double> v;
  for (const auto& b : box_records) v.push_back(b.centre_error);
  return quantile(v, 0.5);
}

std::optional<double> GtMetrics::volumeRatioMedian() const {
  if (box_records.empty()) return std::nullopt;
  std::vector<double> v;
  for (const auto& b : box_records) v.push_back(b.size_ratio.x * b.size_ratio.y * b.size_ratio.z);
  return quantile(v, 0.5);
}

GtMetrics& GtMetrics::operator+=(const GtMetrics& o) {
  box_records.insert(box_records.end(), o.box_records.begin(), o.box_records.end());
  pairs += o.pairs;
  unplaced += o.unplaced;
  category_mismatch += o.category_mismatch;
  missing_generated += o.missing_generated;
  extra_generated += o.extra_generated;
  iou_sum += o.iou_sum;
  centre_sum += o.centre_sum;
  size_sum += o.size_sum;
  chamfer_sum += o.chamfer_sum;
  chamfer_n += o.chamfer_n;
  iou_n += o.iou_n;
  box_n += o.box_n;
  top1_hits += o.top1_hits;
  top1_n += o.top1_n;
  return *this;
}

Json GtMetrics::toJson(bool with_objects) const {
  Json j = {{"gt_iou", optionalJson(iou())},
            {"gt_top1", optionalJson(top1())},
            {"gt_chamfer", optionalJson(chamfer())},
            {"gt_centre_error", optionalJson(centreError())},
            {"gt_size_error", optionalJson(sizeError())},
            {"gt_centre_error_median", optionalJson(centreErrorMedian())},
            {"gt_volume_ratio_median", optionalJson(volumeRatioMedian())},
            {"gt_pairs", pairs},
            {"gt_iou_pairs", iou_n},
            {"gt_top1_known", top1_n},
            {"gt_top1_hits", top1_hits},
            {"gt_chamfer_pairs", chamfer_n},
            {"gt_unplaced", unplaced},
            {"gt_category_mismatch", category_mismatch},
            {"gt_missing_generated", missing_generated},
            {"gt_extra_generated", extra_generated}};
  std::map<std::string, std::array<std::vector<double>, 4>> by_class;  // x, y, z, volume
  for (const auto& b : box_records) {
    auto& c = by_class[b.category];
    for (int a = 0; a < 3; ++a) c[a].push_back(b.size_ratio[a]);
    c[3].push_back(b.size_ratio.x * b.size_ratio.y * b.size_ratio.z);
  }
  Json ratio = Json::object();
  for (const auto& [cls, c] : by_class)
    ratio[cls] = {{"n", c[3].size()}, {"x", spread(c[0])}, {"y", spread(c[1])}, {"z", spread(c[2])},
                  {"volume", spread(c[3])}};
  j["gt_box_ratio"] = ratio;
  if (with_objects) {
    Json list = Json::array();
    for (const auto& o : objects) {
      Json e = {{"index", o.index},
                {"category", o.category},
                {"iou", optionalJson(o.iou)},
                {"top1", o.top1 ? Json(*o.top1) : Json(nullptr)},
                {"chamfer", optionalJson(o.chamfer)},
                {"centre_error", optionalJson(o.centre_error)},
                {"size_error", optionalJson(o.size_error)}};
      if (o.size_ratio) e["size_ratio"] = {o.size_ratio->x, o.size_ratio->y, o.size_ratio->z};
      if (o.gt_from_box) e["gt_from_box"] = true;
      list.push_back(e);
    }
    j["gt_objects"] = list;
  }
  return j;
}

GtMetrics gtMetrics(const std::vector<ComparedObject>& generated, const std::vector<ComparedObject>& truth,
                    const Lattice& lattice, int threads, const std::string& origin) {
  const auto gen = byIndex(generated, origin, "generated");
  const auto tru = byIndex(truth, origin, "ground-truth");
  GtMetrics r;
  // Meshes to voxelise, two per IoU pair: [generated, true] of objects[voxel_pair[k]].
  std::vector<Mesh> meshes;
  std::vector<std::size_t> voxel_pair;
  for (const auto& [index, t] : tru) {
    const auto g_it = gen.find(index);
    if (g_it == gen.end()) {
      ++r.missing_generated;
      continue;
    }
    const ComparedObject& g = *g_it->second;
    if (g.category != t->category) {
      ++r.category_mismatch;
      spdlog::warn("{}: object {} is {} but {} in the ground truth; not compared", origin, index, g.category,
                   t->category);
      continue;
    }
    ++r.pairs;
    if (!g.placed) {
      ++r.unplaced;
      continue;
    }
    GtObjectMetrics m;
    m.index = index;
    m.category = g.category;
    if (g.model_id && t->model_id) {
      m.top1 = *g.model_id == *t->model_id;
      ++r.top1_n;
      r.top1_hits += *m.top1;
    }
    if (g.box && t->box) {
      m.centre_error = glm::length(glm::dvec3(g.box->position) - glm::dvec3(t->box->position));
      const glm::dvec3 d = glm::abs(2.0 * (glm::dvec3(g.box->size) - glm::dvec3(t->box->size)));
      m.size_error = (d.x + d.y + d.z) / 3.0;
      m.size_ratio = glm::dvec3(g.box->size) / glm::max(glm::dvec3(t->box->size), glm::dvec3(1e-6));
      r.box_records.push_back({m.category, *m.centre_error, *m.size_ratio});
      ++r.box_n;
      r.centre_sum += *m.centre_error;
      r.size_sum += *m.size_error;
    }
    if (g.mesh && t->mesh) {
      m.chamfer = surfaceChamfer(*g.mesh, *t->mesh);
      if (m.chamfer) {
        r.chamfer_sum += *m.chamfer;
        ++r.chamfer_n;
      }
    }
    if (g.mesh && (t->mesh || t->box)) {
      m.gt_from_box = !t->mesh;
      meshes.push_back(*g.mesh);
      meshes.push_back(t->mesh ? *t->mesh : boxMesh(*t->box));
      voxel_pair.push_back(r.objects.size());
    }
    r.objects.push_back(std::move(m));
  }
  for (const auto& [index, g] : gen) r.extra_generated += tru.count(index) ? 0 : 1;

  const auto solids = solidVoxelSets(meshes, lattice, threads);
  for (std::size_t k = 0; k < voxel_pair.size(); ++k) {
    const OccupancyGrid &a = solids[2 * k], &b = solids[2 * k + 1];
    const std::size_t inter = intersectionCount(a, b);
    const std::size_t uni = voxelCount(a) + voxelCount(b) - inter;
    if (!uni) continue;  // both empty: nothing to compare
    const double iou = static_cast<double>(inter) / static_cast<double>(uni);
    r.objects[voxel_pair[k]].iou = iou;
    r.iou_sum += iou;
    ++r.iou_n;
  }
  return r;
}

}  // namespace voxscene
