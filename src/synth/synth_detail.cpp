#include "synth/synth_detail.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "voxscene/error.h"

namespace voxscene {

namespace synth {

bool ModelPool::has(const std::string& cls) const {
  auto it = by_class.find(cls);
  return it != by_class.end() && !it->second.empty();
}

float quarterAngle(int k) {
  static const float a[4] = {0.f, static_cast<float>(M_PI_2), -static_cast<float>(M_PI), -static_cast<float>(M_PI_2)};
  return a[((k % 4) + 4) % 4];
}

glm::vec2 rotateQuarter(int k, glm::vec2 v) {
  // x' = cos·x + sin·z, z' = −sin·x + cos·z with exact quarter-turn cos/sin.
  switch (((k % 4) + 4) % 4) {
    case 1: return {v.y, -v.x};
    case 2: return {-v.x, -v.y};
    case 3: return {-v.y, v.x};
    default: return v;
  }
}

glm::mat4 quarterMatrix(int k) {
  const glm::vec2 ex = rotateQuarter(k, {1.f, 0.f}), ez = rotateQuarter(k, {0.f, 1.f});
  glm::mat4 m(1.f);
  m[0] = glm::vec4(ex.x, 0.f, ex.y, 0.f);
  m[2] = glm::vec4(ez.x, 0.f, ez.y, 0.f);
  return m;
}

Box placementBox(const Aabb& raw, int k, const glm::vec3& pos, const std::string& cls) {
  Box b;
  const glm::vec3 c = raw.centre();
  const glm::vec2 cxz = rotateQuarter(k, {c.x, c.z});
  b.position = pos + glm::vec3(cxz.x, c.y, cxz.y);
  b.size = 0.5f * raw.extent();
  b.angle = quarterAngle(k);
  b.category = cls;
  return b;
}

void splitHeight(float y, float s, int& j, std::int64_t& residue_q) {
  j = static_cast<int>(std::floor(y / s));
  residue_q = std::llround((static_cast<double>(y) - j * static_cast<double>(s)) * 1e5);
  if (residue_q >= std::llround(s * 1e5)) {  // rounding hit the next voxel
    ++j;
    residue_q = 0;
  }
}

std::shared_ptr<const OccupancyGrid> VoxelCache::get(const std::string& key, const Mesh& mesh, int k,
                                                     std::int64_t residue_q) {
  const auto id = std::make_tuple(key, k, residue_q);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(id);
    if (it != cache_.end()) return it->second;
  }
  if (turn_ && ((k % 4) + 4) % 4 != 0) {
    auto occ = std::make_shared<const OccupancyGrid>(turnGrid(*get(key, mesh, 0, residue_q), k));
    std::lock_guard<std::mutex> lock(mutex_);
    return cache_.emplace(id, occ).first->second;
  }
  Mesh placed = mesh;
  placed.transform(glm::translate(glm::mat4(1.f), glm::vec3(0.f, static_cast<float>(residue_q * 1e-5), 0.f)) *
                   quarterMatrix(k));
  Lattice lat;
  lat.voxel_size = s_;
  OccupancyGrid grid = voxelizeMesh(placed, lat, opt_);
  for (int pass = 0; pass < erode_; ++pass) grid = erodeOnce(grid);
  auto occ = std::make_shared<const OccupancyGrid>(std::move(grid));
  std::lock_guard<std::mutex> lock(mutex_);
  return cache_.emplace(id, occ).first->second;  // a racing thread's equal grid may win
}

OccupancyGrid turnGrid(const OccupancyGrid& g, int k) {
  k = ((k % 4) + 4) % 4;
  // Voxel (i, l) has its centre at ((i + 1/2) s, (l + 1/2) s); rotateQuarter takes that
  // centre to another voxel's: k = 1 (x, z) -> (z, -x), 2 -> (-x, -z), 3 -> (-z, x).
  auto to = [k](glm::ivec3 v) {
    switch (k) {
      case 1: return glm::ivec3(v.z, v.y, -v.x - 1);
      case 2: return glm::ivec3(-v.x - 1, v.y, -v.z - 1);
      case 3: return glm::ivec3(-v.z - 1, v.y, v.x);
      default: return v;
    }
  };
  if (g.data.empty()) return OccupancyGrid(g.lo, glm::ivec3(0), 0);
  const glm::ivec3 a = to(g.lo), b = to(g.lo + g.dims - 1);
  OccupancyGrid out(glm::min(a, b), glm::abs(b - a) + 1, 0);
  for (int z = 0; z < g.dims.z; ++z)
    for (int y = 0; y < g.dims.y; ++y)
      for (int x = 0; x < g.dims.x; ++x)
        if (g.data[g.offset(x, y, z)]) out.at(to(g.lo + glm::ivec3(x, y, z))) = 1;
  return out;
}

std::shared_ptr<const OccupancyGrid> VoxelCache::get(const std::string& model_id, int k, std::int64_t residue_q) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(std::make_tuple(model_id, k, residue_q));
    if (it != cache_.end()) return it->second;
  }
  return get(model_id, *db_.loadMesh(model_id), k, residue_q);
}

int VoxelCache::voxelizations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(cache_.size());
}

VoxelWorld::VoxelWorld(float s, const Polygon2& floor, int top) : s_(s) {
  Aabb b;
  for (const auto& p : floor) b.add(glm::vec3(p.x, 0.f, p.y));
  const glm::ivec3 lo(static_cast<int>(std::floor(b.lo.x / s)) - 2, 0, static_cast<int>(std::floor(b.lo.z / s)) - 2);
  const glm::ivec3 hi(static_cast<int>(std::ceil(b.hi.x / s)) + 2, top, static_cast<int>(std::ceil(b.hi.z / s)) + 2);
  ids_ = DenseGrid<std::int32_t>(lo, hi - lo + 1, 0);
  Lattice lat;
  lat.voxel_size = s;
  // Columns whose centre is outside the floor are wall, as in voxelizeRoom.
  for (int z = 0; z < ids_.dims.z; ++z)
    for (int x = 0; x < ids_.dims.x; ++x) {
      const glm::vec3 c = lat.centre(lo + glm::ivec3(x, 0, z));
      if (pointInPolygon(floor, {c.x, c.z})) continue;
      for (int y = 0; y < ids_.dims.y; ++y) ids_.data[ids_.offset(x, y, z)] = -1;
    }
}

void VoxelWorld::addStructure(const OccupancyGrid& occ) { add(occ, glm::ivec3(0), -1); }

bool VoxelWorld::fits(const OccupancyGrid& occ, glm::ivec3 shift, int contact_y) const {
  const glm::ivec3 base = occ.lo + shift;
  for (int z = 0; z < occ.dims.z; ++z)
    for (int y = 0; y < occ.dims.y; ++y) {
      const int ly = base.y + y;
      if (ly < 0) continue;  // below the floor: outside every room grid
      for (int x = 0; x < occ.dims.x; ++x) {
        if (!occ.data[occ.offset(x, y, z)]) continue;
        const glm::ivec3 ijk = base + glm::ivec3(x, y, z);
        if (!ids_.contains(ijk)) return false;
        const std::int32_t v = ids_.at(ijk);
        if (v > 0 || (v < 0 && ly > contact_y)) return false;
      }
    }
  return true;
}

void VoxelWorld::add(const OccupancyGrid& occ, glm::ivec3 shift, int id) {
  const glm::ivec3 base = occ.lo + shift;
  for (int z = 0; z < occ.dims.z; ++z)
    for (int y = 0; y < occ.dims.y; ++y)
      for (int x = 0; x < occ.dims.x; ++x) {
        if (!occ.data[occ.offset(x, y, z)]) continue;
        const glm::ivec3 ijk = base + glm::ivec3(x, y, z);
        if (!ids_.contains(ijk)) continue;
        std::int32_t& v = ids_.at(ijk);
        if (v == 0 || id < 0) v = id;
      }
}

}  // namespace synth

}  // namespace voxscene
