#include "voxscene/retrieve/retriever.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/retrieve/collision_aware.h"

namespace voxscene {

float anisotropy(const glm::vec3& box_half, const glm::vec3& asset_half) {
  const glm::vec3 f = glm::max(box_half, glm::vec3(1e-3f)) / glm::max(asset_half, glm::vec3(1e-3f));
  return std::max(f.x, std::max(f.y, f.z)) / std::min(f.x, std::min(f.y, f.z));
}

UnitShape queryShapeFromGrid(const InstanceGrid& grid, std::int32_t id, const Box& box, int k) {
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(k) * k * k, 0);
  const glm::mat3 r = yawMatrix(box.angle);
  const glm::vec3 half = glm::max(box.size, glm::vec3(1e-4f));
  const Lattice& lat = grid.lattice();
  // Cell centre -> grid-local voxel coordinates is affine: g = g0 + x dx + y dy + z dz,
  // with local = (2 (ijk + 0.5) / K - 1) * half and world = R local + position.
  const float inv_vs = 1.f / lat.voxel_size;
  const glm::vec3 lo = glm::vec3(grid.lo());
  const auto toGrid = [&](const glm::vec3& local) { return (r * local + box.position - lat.origin) * inv_vs - lo; };
  const float step = 2.f / static_cast<float>(k);
  const glm::vec3 g0 = toGrid((glm::vec3(0.5f * step) - 1.f) * half);
  const glm::vec3 dx = r * glm::vec3(step * half.x, 0.f, 0.f) * inv_vs;
  const glm::vec3 dy = r * glm::vec3(0.f, step * half.y, 0.f) * inv_vs;
  const glm::vec3 dz = r * glm::vec3(0.f, 0.f, step * half.z) * inv_vs;
  const DenseGrid<std::int32_t>& ids = grid.ids();
  const glm::ivec3 dims = ids.dims;
  std::size_t i = 0;
  for (int z = 0; z < k; ++z)
    for (int y = 0; y < k; ++y) {
      const glm::vec3 row = g0 + static_cast<float>(y) * dy + static_cast<float>(z) * dz;
      for (int x = 0; x < k; ++x, ++i) {
        const glm::vec3 g = row + static_cast<float>(x) * dx;
        const int gx = static_cast<int>(std::floor(g.x)), gy = static_cast<int>(std::floor(g.y)),
                  gz = static_cast<int>(std::floor(g.z));
        if (gx < 0 || gy < 0 || gz < 0 || gx >= dims.x || gy >= dims.y || gz >= dims.z) continue;
        occ[i] = ids.data[ids.offset(gx, gy, gz)] == id;
      }
    }
  return UnitShape::fromOccupancy(occ, k);
}

glm::mat4 placementMatrix(const IndexedAsset& a, const Box& box) {
  const glm::vec3 s = box.size / glm::max(a.half_size, glm::vec3(1e-6f));
  const glm::mat3 r = yawMatrix(box.angle);
  glm::mat4 m(1.f);
  // Columns: R * diag(s), translation box.position - R * diag(s) * centre.
  const glm::mat3 rs(r[0] * s.x, r[1] * s.y, r[2] * s.z);
  m[0] = glm::vec4(rs[0], 0.f);
  m[1] = glm::vec4(rs[1], 0.f);
  m[2] = glm::vec4(rs[2], 0.f);
  m[3] = glm::vec4(box.position - rs * a.centre, 1.f);
  return m;
}

Retriever::Retriever(const AssetIndex& index, std::string room_type, const RetrieveConfig& cfg)
    : index_(index), room_type_(std::move(room_type)), cfg_(cfg), table_(cfg.sigma, index.resolution()) {
  if (index.resolution() != cfg.asset_resolution)
    throw ConfigError("retrieve: the asset index has resolution " + std::to_string(index.resolution()) +
                      ", the config asks for retrieve.asset_resolution " + std::to_string(cfg.asset_resolution));
  const auto& assets = index.assets();
  for (std::size_t i = 0; i < assets.size(); ++i) {
    const std::string c = assetClass(assets[i], room_type_);
    if (!c.empty()) by_class_[c].push_back(static_cast<int>(i));
  }
}

const std::vector<int>& Retriever::candidates(const std::string& cls) const {
  static const std::vector<int> none;
  auto it = by_class_.find(cls);
  return it == by_class_.end() ? none : it->second;
}

std::string Retriever::substituteClass(const std::string& cls, const glm::vec3& box_half) const {
  auto words = [](const std::string& s) {
    std::set<std::string> w;
    std::size_t a = 0;
    while (a <= s.size()) {
      const std::size_t b = std::min(s.find('_', a), s.size());
      if (b > a) w.insert(s.substr(a, b - a));
      a = b + 1;
    }
    return w;
  };
  const std::set<std::string> mine = words(cls);
  std::string best;
  std::size_t best_shared = 0;
  float best_dist = 0.f;
  for (const auto& [other, ids] : by_class_) {
    if (ids.empty() || other == cls) continue;
    std::size_t shared = 0;
    for (const auto& w : words(other)) shared += mine.count(w);
    if (shared == 0) continue;
    glm::vec3 mean(0.f);
    for (int i : ids) mean += index_.assets()[i].half_size / static_cast<float>(ids.size());
    const float dist = glm::length(mean - box_half);
    if (shared > best_shared || (shared == best_shared && dist < best_dist)) {
      best = other;
      best_shared = shared;
      best_dist = dist;
    }
  }
  return best;
}

namespace {
void sortBest(std::vector<RankedCandidate>& v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const RankedCandidate& a, const RankedCandidate& b) { return a.score > b.score; });
}
}  // namespace

std::vector<RankedCandidate> Retriever::rank(const UnitShape& query, const std::string& cls, const glm::vec3& box_half,
                                             DistanceBackend backend, bool* fallback) const {
  const std::vector<int>& cand = candidates(cls);
  if (fallback) *fallback = false;
  std::vector<RankedCandidate> out;
  std::vector<RankedCandidate> all;
  all.reserve(cand.size());
  for (int i : cand) all.push_back({i, 0.0, anisotropy(box_half, index_.assets()[i].half_size)});
  for (const auto& c : all)
    if (c.anisotropy <= cfg_.anisotropy_threshold) out.push_back(c);
  if (out.empty()) {
    if (all.empty()) return out;
    // Nothing passes t_a: the least distorted model rather than none.
    out.push_back(*std::min_element(all.begin(), all.end(), [](const RankedCandidate& a, const RankedCandidate& b) {
      return a.anisotropy < b.anisotropy;
    }));
    if (fallback) *fallback = true;
  }
  if (backend == DistanceBackend::kDistanceTransform) {
    // Exact top_k; candidates that cannot reach it are pruned by their upper bound.
    std::vector<const UnitShape*> shapes;
    for (const auto& c : out) shapes.push_back(&index_.assets()[c.asset].shape);
    const auto top = topSoftChamfer(query, shapes, cfg_.top_k, table_);
    std::vector<RankedCandidate> ranked;
    for (const auto& t : top) {
      ranked.push_back(out[t.candidate]);
      ranked.back().score = t.score;
    }
    return ranked;
  } else {
    const KdTreeShape qt(query);
    for (auto& c : out) c.score = softChamfer(qt, KdTreeShape(index_.assets()[c.asset].shape), table_);
  }
  sortBest(out);
  return out;
}

std::vector<RankedCandidate> Retriever::rankBySize(const std::string& cls, const glm::vec3& box_half) const {
  std::vector<RankedCandidate> out;
  for (int i : candidates(cls)) {
    const IndexedAsset& a = index_.assets()[i];
    out.push_back({i, -static_cast<double>(glm::length(a.half_size - box_half)), anisotropy(box_half, a.half_size)});
  }
  sortBest(out);
  return out;
}

std::vector<int> Retriever::styleComponents(const std::vector<RetrievalObject>& objects) const {
  const std::size_t n = objects.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const auto sizesClose = [&](const glm::vec3& a, const glm::vec3& b) {
    const glm::vec3 lo = glm::max(glm::min(a, b), glm::vec3(1e-6f)), hi = glm::max(a, b);
    const glm::vec3 r = hi / lo;
    return r.x <= cfg_.style_size_ratio && r.y <= cfg_.style_size_ratio && r.z <= cfg_.style_size_ratio;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto& a = objects[i];
      const auto& b = objects[j];
      if (a.category != b.category || a.shape.empty() || b.shape.empty()) continue;
      if (!sizesClose(a.box.size, b.box.size)) continue;
      if (occupancyIoU(a.shape, b.shape) > cfg_.style_iou) parent[find(static_cast<int>(j))] = find(static_cast<int>(i));
    }
  // Label each component by its first member.
  std::vector<int> first(n, -1), out(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (candidates(objects[i].category).empty()) continue;
    const int r = find(static_cast<int>(i));
    if (first[r] < 0) first[r] = static_cast<int>(i);
    out[i] = first[r];
  }
  return out;
}

std::vector<Placement> Retriever::retrieve(const std::vector<RetrievalObject>& objects,
                                           const RetrieveOptions& opt) const {
  std::vector<Placement> out(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const RetrievalObject& o = objects[i];
    Placement& p = out[i];
    std::string cls = o.category;
    if (candidates(cls).empty()) {
      cls = substituteClass(o.category, o.box.size);
      if (cls.empty()) {
        spdlog::warn("retrieve: object {} ({}): the index has no model of this class or of a related one for room "
                     "type {}",
                     i, o.category, room_type_);
        continue;
      }
      spdlog::warn("retrieve: object {} ({}): the index has no model of this class; using a {} model", i, o.category,
                   cls);
      p.model_class = cls;
    }
    if (opt.method == RetrievalMethod::kSize || o.shape.empty()) {
      if (opt.method == RetrievalMethod::kChamfer)
        spdlog::warn("retrieve: object {} ({}): no voxel inside its box; chosen by size", i, o.category);
      p.top = rankBySize(cls, o.box.size);
    } else {
      p.top = rank(o.shape, cls, o.box.size, opt.backend, &p.fallback);
      if (p.fallback)
        spdlog::warn("retrieve: object {} ({}): no model within anisotropy threshold {}; using the least distorted "
                     "({}, distortion {:.2f})",
                     i, o.category, cfg_.anisotropy_threshold, index_.assets()[p.top[0].asset].model_id,
                     p.top[0].anisotropy);
    }
    if (p.top.size() > static_cast<std::size_t>(cfg_.top_k)) p.top.resize(cfg_.top_k);
    p.asset = p.top.front().asset;
  }

  // Style clusters: every member takes the top-1 model of the best-scoring member.
  if (opt.style_cluster && opt.method == RetrievalMethod::kChamfer) {
    const std::vector<int> comp = styleComponents(objects);
    std::map<int, int> best;  // component -> representative
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (comp[i] < 0 || out[i].top.empty()) continue;
      auto it = best.find(comp[i]);
      if (it == best.end() || out[i].top[0].score > out[it->second].top[0].score) best[comp[i]] = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (comp[i] < 0 || out[i].top.empty()) continue;
      const int rep = best.at(comp[i]);
      out[i].cluster = rep;
      out[i].asset = out[rep].top[0].asset;
    }
  }

  if (opt.collision_aware) {
    const CollisionAwareStats st = chooseCollisionAware(index_, objects, out, opt.collision_pitch);
    spdlog::debug("retrieve: collision-aware changed {} models, shared solid voxels {} -> {}", st.changed,
                  st.shared_before, st.shared_after);
  }

  for (std::size_t i = 0; i < objects.size(); ++i) {
    Placement& p = out[i];
    if (p.asset < 0) continue;
    const IndexedAsset& a = index_.assets()[p.asset];
    p.score = objects[i].shape.empty() ? 0.0 : softChamfer(objects[i].shape, a.shape, table_);
    p.matrix = placementMatrix(a, objects[i].box);
  }
  return out;
}

}  // namespace voxscene
