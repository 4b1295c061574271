#include "voxscene/physics/collision_boxes.h"

#include <algorithm>

#include "voxscene/error.h"
#include "voxscene/voxel/solid_voxels.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {
namespace {

// A box of voxels, [lo, hi) in the grid's local indices.
struct VoxelRange {
  glm::ivec3 lo, hi;
};

// Disjoint boxes covering exactly the occupied voxels: from the lowest voxel up (supports
// before what they carry), each grown along x, then z, then y.
std::vector<VoxelRange> mergeRanges(const OccupancyGrid& solid) {
  const glm::ivec3 d = solid.dims;
  std::vector<std::uint8_t> taken(solid.size(), 0);
  auto free = [&](int x, int y, int z) {
    const std::size_t o = solid.offset(x, y, z);
    return solid.data[o] && !taken[o];
  };
  std::vector<VoxelRange> ranges;
  for (int y = 0; y < d.y; ++y)
    for (int z = 0; z < d.z; ++z)
      for (int x = 0; x < d.x; ++x) {
        if (!free(x, y, z)) continue;
        int x1 = x + 1;
        while (x1 < d.x && free(x1, y, z)) ++x1;
        auto rowFree = [&](int yy, int zz) {
          for (int xx = x; xx < x1; ++xx)
            if (!free(xx, yy, zz)) return false;
          return true;
        };
        int z1 = z + 1;
        while (z1 < d.z && rowFree(y, z1)) ++z1;
        auto layerFree = [&](int yy) {
          for (int zz = z; zz < z1; ++zz)
            if (!rowFree(yy, zz)) return false;
          return true;
        };
        int y1 = y + 1;
        while (y1 < d.y && layerFree(y1)) ++y1;
        for (int yy = y; yy < y1; ++yy)
          for (int zz = z; zz < z1; ++zz)
            for (int xx = x; xx < x1; ++xx) taken[solid.offset(xx, yy, zz)] = 1;
        ranges.push_back({{x, y, z}, {x1, y1, z1}});
      }
  return ranges;
}

// `fine` with each k x k x k block of voxels one voxel, occupied where any of it is.
OccupancyGrid coarsened(const OccupancyGrid& fine, int k) {
  OccupancyGrid out(glm::ivec3(0), (fine.dims + k - 1) / k, 0);
  for (int z = 0; z < fine.dims.z; ++z)
    for (int y = 0; y < fine.dims.y; ++y)
      for (int x = 0; x < fine.dims.x; ++x)
        if (fine.data[fine.offset(x, y, z)]) out.data[out.offset(x / k, y / k, z / k)] = 1;
  return out;
}

// The bounds of the occupied voxels of `fine` inside `r` (fine indices).
VoxelRange occupiedBounds(const OccupancyGrid& fine, const VoxelRange& r) {
  VoxelRange b{r.hi, r.lo};
  for (int z = r.lo.z; z < r.hi.z; ++z)
    for (int y = r.lo.y; y < r.hi.y; ++y)
      for (int x = r.lo.x; x < r.hi.x; ++x)
        if (fine.data[fine.offset(x, y, z)]) {
          b.lo = glm::min(b.lo, glm::ivec3(x, y, z));
          b.hi = glm::max(b.hi, glm::ivec3(x + 1, y + 1, z + 1));
        }
  return b;
}

// The part of `fine` inside `r` as a grid of its own.
OccupancyGrid cropped(const OccupancyGrid& fine, const VoxelRange& r) {
  OccupancyGrid out(glm::ivec3(0), r.hi - r.lo, 0);
  for (int z = r.lo.z; z < r.hi.z; ++z)
    for (int y = r.lo.y; y < r.hi.y; ++y)
      for (int x = r.lo.x; x < r.hi.x; ++x)
        out.data[out.offset(x - r.lo.x, y - r.lo.y, z - r.lo.z)] = fine.data[fine.offset(x, y, z)];
  return out;
}

// Coarse boxes (fine indices, trimmed) hold air where the shape is not boxy: under a
// bed's frame, between a chair's legs. While the cap allows, the box holding the most air
// is replaced by the exact boxes of its fine voxels.
void refineEmptiest(const OccupancyGrid& fine, int max_boxes, std::vector<VoxelRange>& ranges) {
  struct Candidate {
    std::size_t index;
    long long air;
  };
  std::vector<Candidate> order;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const glm::ivec3 d = ranges[i].hi - ranges[i].lo;
    const long long volume = static_cast<long long>(d.x) * d.y * d.z;
    order.push_back({i, volume - static_cast<long long>(voxelCount(cropped(fine, ranges[i])))});
  }
  std::sort(order.begin(), order.end(), [](const Candidate& a, const Candidate& b) { return a.air > b.air; });
  std::vector<VoxelRange> added;
  std::vector<bool> replaced(ranges.size(), false);
  std::size_t count = ranges.size();
  for (const Candidate& c : order) {
    if (c.air <= 0) break;
    const VoxelRange& r = ranges[c.index];
    std::vector<VoxelRange> exact = mergeRanges(cropped(fine, r));
    if (count - 1 + exact.size() > static_cast<std::size_t>(max_boxes)) continue;
    count += exact.size() - 1;
    replaced[c.index] = true;
    for (VoxelRange& e : exact) added.push_back({e.lo + r.lo, e.hi + r.lo});
  }
  std::vector<VoxelRange> out;
  for (std::size_t i = 0; i < ranges.size(); ++i)
    if (!replaced[i]) out.push_back(ranges[i]);
  out.insert(out.end(), added.begin(), added.end());
  ranges = std::move(out);
}

}  // namespace

std::vector<CollisionBox> mergeVoxelBoxes(const OccupancyGrid& solid, const Lattice& lattice) {
  std::vector<CollisionBox> boxes;
  for (const VoxelRange& r : mergeRanges(solid)) {
    const glm::vec3 lo = lattice.origin + glm::vec3(solid.lo + r.lo) * lattice.voxel_size;
    const glm::vec3 hi = lattice.origin + glm::vec3(solid.lo + r.hi) * lattice.voxel_size;
    boxes.push_back({0.5f * (lo + hi), 0.5f * (hi - lo)});
  }
  return boxes;
}

CollisionCompound collisionCompound(const Mesh& mesh, float pitch, int max_boxes, bool fill_interior) {
  if (!(pitch > 0.f)) throw ConfigError("collision pitch must be > 0 (got " + std::to_string(pitch) + ")");
  if (max_boxes < 1) throw ConfigError("collision boxes per object must be >= 1");
  CollisionCompound c;
  if (mesh.empty()) return c;
  const Aabb b = mesh.bounds();
  const Lattice lattice{pitch, b.lo};
  const OccupancyGrid fine = fill_interior ? solidVoxels(mesh, lattice) : shellVoxels(mesh, lattice);
  // Merged at k times the pitch until the boxes fit the cap, then each box trimmed to the
  // fine voxels it holds (the faces stay as exact as the pitch wherever the shape is
  // boxy), and the boxes holding the most air made exact while the cap allows.
  std::vector<VoxelRange> ranges;
  for (int k = 1;; ++k) {
    ranges = mergeRanges(k == 1 ? fine : coarsened(fine, k));
    if (static_cast<int>(ranges.size()) <= max_boxes) {
      for (VoxelRange& r : ranges) r = occupiedBounds(fine, {r.lo * k, glm::min(r.hi * k, fine.dims)});
      if (k > 1) refineEmptiest(fine, max_boxes, ranges);
      c.pitch = pitch * static_cast<float>(k);
      break;
    }
  }
  // Surface voxels stand out of the surface by half a voxel on average: each face is
  // drawn in by that much (keeping a box at least a voxel thick), except where the mesh's
  // own bounds clip it, which are exact. So neighbours that touch do not overlap.
  for (const VoxelRange& r : ranges) {
    glm::vec3 lo = lattice.origin + glm::vec3(fine.lo + r.lo) * pitch;
    glm::vec3 hi = lattice.origin + glm::vec3(fine.lo + r.hi) * pitch;
    for (int a = 0; a < 3; ++a) {
      if (b.hi[a] - b.lo[a] < pitch) continue;  // a flat mesh keeps its one voxel
      const float in = std::max(0.f, std::min(0.5f * pitch, 0.5f * (hi[a] - lo[a] - pitch)));
      lo[a] = lo[a] <= b.lo[a] ? b.lo[a] : lo[a] + in;
      hi[a] = hi[a] >= b.hi[a] ? b.hi[a] : hi[a] - in;
    }
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) continue;
    c.boxes.push_back({0.5f * (lo + hi), 0.5f * (hi - lo)});
    c.volume += double(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  }
  return c;
}

}  // namespace voxscene
