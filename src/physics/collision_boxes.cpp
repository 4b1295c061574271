#include "voxscene/physics/collision_boxes.h"

#include <algorithm>
#include <optional>

#include "voxscene/error.h"
#include "voxscene/geometry/surface_in_box.h"
#include "voxscene/voxel/solid_voxels.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {
namespace {

// A box of voxels, [lo, hi) in the grid's local indices.
struct VoxelRange {
  glm::ivec3 lo, hi;
};

// Disjoint boxes covering exactly the occupied voxels: from the lowest voxel up (supports
// before what they carry), each grown along x, then z, then y. With `split_columns` a box
// grows up only while what surrounds it stays the same (a leg stops where the table's top
// begins), so that its sides, with nothing beyond them, can lie on the surface.
std::vector<VoxelRange> mergeRanges(const OccupancyGrid& solid, bool split_columns = false) {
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
        auto ring = [&](int yy) {
          std::vector<std::uint8_t> r;
          for (int zz = z - 1; zz <= z1; ++zz)
            for (int xx = x - 1; xx <= x1; ++xx) {
              const bool edge = zz < z || zz >= z1 || xx < x || xx >= x1;
              if (edge) r.push_back(zz >= 0 && zz < d.z && xx >= 0 && xx < d.x && solid.data[solid.offset(xx, yy, zz)]);
            }
          return r;
        };
        const std::vector<std::uint8_t> around = split_columns ? ring(y) : std::vector<std::uint8_t>{};
        int y1 = y + 1;
        while (y1 < d.y && layerFree(y1) && (!split_columns || ring(y1) == around)) ++y1;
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
void refineEmptiest(const OccupancyGrid& fine, int max_boxes, bool split_columns, std::vector<VoxelRange>& ranges) {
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
    std::vector<VoxelRange> exact = mergeRanges(cropped(fine, r), split_columns);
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

// Whether no voxel of `fine` lies just beyond the face of `r` on `axis` (its upper face
// where `upper`), over the face's whole extent.
bool nothingBeyond(const OccupancyGrid& fine, const VoxelRange& r, int axis, bool upper) {
  const int layer = upper ? r.hi[axis] : r.lo[axis] - 1;
  if (layer < 0 || layer >= fine.dims[axis]) return true;
  glm::ivec3 lo = r.lo, hi = r.hi;
  lo[axis] = layer, hi[axis] = layer + 1;
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x)
        if (fine.data[fine.offset(x, y, z)]) return false;
  return true;
}

// Whether some face of `r` has nothing of `fine` beyond it. Such a box with no surface
// inside it is not inside the model: the surface band reaches up to a voxel past the
// surface, and a box of only those voxels is air (a 5 mm ledge on a board's front edge).
bool hasOuterFace(const OccupancyGrid& fine, const VoxelRange& r) {
  for (int a = 0; a < 3; ++a)
    if (nothingBeyond(fine, r, a, true) || nothingBeyond(fine, r, a, false)) return true;
  return false;
}

// The box of the voxels `r` as the physics engine gets it, or nullopt where it is air.
// Surface voxels stand out of the surface by up to a voxel, which is how deep touching
// neighbours' compounds would start inside each other (a physics engine throws them
// apart). Where nothing of the model lies beyond a face, the face goes where the model's
// surface inside the box ends (the triangles clipped to it: a leg 1.2 cm thick in a 2 cm
// column is 1.2 cm). Of a shell, whose unfilled inside is empty too, only the top is known
// to be outside: the top a board's items stand on. Other faces are drawn in by half a
// voxel (keeping a box at least a voxel thick); the mesh's `bounds` clip every face.
std::optional<Aabb> boxOnSurface(const VoxelRange& r, const OccupancyGrid& fine, const Lattice& lattice,
                                 const Aabb& bounds, const SurfaceInBox& surface, bool fill_interior) {
  const float pitch = lattice.voxel_size;
  const glm::vec3 voxel_lo = lattice.origin + glm::vec3(fine.lo + r.lo) * pitch;
  const glm::vec3 voxel_hi = lattice.origin + glm::vec3(fine.lo + r.hi) * pitch;
  const Aabb inside = surface.boundsInside({voxel_lo, voxel_hi});
  if (inside.empty() && (!fill_interior || hasOuterFace(fine, r))) return std::nullopt;  // air the band took in
  const float thinnest = 0.25f * pitch;
  glm::vec3 lo = voxel_lo, hi = voxel_hi;
  for (int a = 0; a < 3; ++a) {
    if (bounds.hi[a] - bounds.lo[a] < pitch) continue;  // a flat mesh keeps its one voxel
    const float in = std::max(0.f, std::min(0.5f * pitch, 0.5f * (voxel_hi[a] - voxel_lo[a] - pitch)));
    lo[a] = voxel_lo[a] <= bounds.lo[a] ? bounds.lo[a] : voxel_lo[a] + in;
    hi[a] = voxel_hi[a] >= bounds.hi[a] ? bounds.hi[a] : voxel_hi[a] - in;
    if (inside.empty()) continue;
    const bool top = (fill_interior || a == 1) && nothingBeyond(fine, r, a, true);
    if (top) hi[a] = inside.hi[a];
    if (fill_interior && nothingBeyond(fine, r, a, false)) lo[a] = inside.lo[a];
    if (!fill_interior) {
      // A shell's top keeps a voxel of board under it: on a static box a millimetre or
      // two thick, what stands there jitters.
      if (top) lo[a] = std::min(lo[a], hi[a] - pitch);
    } else if (hi[a] - lo[a] < thinnest) {  // a sheet (an open mesh): thin, not gone
      const float mid = 0.5f * (lo[a] + hi[a]);
      lo[a] = mid - 0.5f * thinnest, hi[a] = mid + 0.5f * thinnest;
    }
  }
  if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) return std::nullopt;
  return Aabb{lo, hi};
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
  // Columns split where their surroundings change for objects only: a shelf's shell would
  // get 60 % more static boxes, and take half as long again to simulate, for no more
  // that stands.
  const bool split_columns = fill_interior;
  std::vector<VoxelRange> ranges;
  for (int k = 1;; ++k) {
    ranges = mergeRanges(k == 1 ? fine : coarsened(fine, k), split_columns);
    if (static_cast<int>(ranges.size()) <= max_boxes) {
      for (VoxelRange& r : ranges) r = occupiedBounds(fine, {r.lo * k, glm::min(r.hi * k, fine.dims)});
      if (k > 1) refineEmptiest(fine, max_boxes, split_columns, ranges);
      c.pitch = pitch * static_cast<float>(k);
      break;
    }
  }
  const SurfaceInBox surface(mesh);
  for (const VoxelRange& r : ranges) {
    const std::optional<Aabb> box = boxOnSurface(r, fine, lattice, b, surface, fill_interior);
    if (!box) continue;
    const glm::vec3 lo = box->lo, hi = box->hi;
    c.boxes.push_back({0.5f * (lo + hi), 0.5f * (hi - lo)});
    c.volume += double(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  }
  return c;
}

}  // namespace voxscene
