// A dense box of voxels on the world-aligned lattice of one voxel size: voxel (i,j,k)
// spans [origin + ijk*s, origin + (ijk+1)*s) in metres. `lo` is the lattice index of
// element (0,0,0), so grids of different objects on one lattice line up exactly.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/error.h"
#include "voxscene/util/limits.h"

namespace voxscene {

// Lattice: voxel size and the world position of lattice index (0,0,0)'s min corner.
struct Lattice {
  float voxel_size = 0.075f;  // metres
  glm::vec3 origin{0.f};      // metres

  glm::vec3 centre(const glm::ivec3& ijk) const { return origin + (glm::vec3(ijk) + 0.5f) * voxel_size; }
  // Index of the voxel containing `p` (floor).
  glm::ivec3 indexOf(const glm::vec3& p) const {
    return glm::ivec3(glm::floor((p - origin) / voxel_size));
  }
};

template <class T>
struct DenseGrid {
  glm::ivec3 lo{0};    // lattice index of element (0,0,0)
  glm::ivec3 dims{0};  // elements per axis
  std::vector<T> data; // x fastest, then y, then z

  DenseGrid() = default;
  DenseGrid(glm::ivec3 lo_, glm::ivec3 dims_, T fill = T{}) : lo(lo_), dims(dims_) {
    VOX_CHECK(dims.x >= 0 && dims.y >= 0 && dims.z >= 0);
    checkGridBudget(dims.x, dims.y, dims.z, sizeof(T), "a voxel grid");  // the backstop; callers say more first
    data.assign(static_cast<std::size_t>(dims.x) * dims.y * dims.z, fill);
  }
  std::size_t size() const { return data.size(); }
  // Local (0-based) index -> linear offset.
  std::size_t offset(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims.y + y) * dims.x + x;
  }
  bool inLocal(const glm::ivec3& l) const {
    return l.x >= 0 && l.y >= 0 && l.z >= 0 && l.x < dims.x && l.y < dims.y && l.z < dims.z;
  }
  bool contains(const glm::ivec3& ijk) const { return inLocal(ijk - lo); }
  T& at(const glm::ivec3& ijk) {
    const glm::ivec3 l = ijk - lo;
    return data[offset(l.x, l.y, l.z)];
  }
  const T& at(const glm::ivec3& ijk) const {
    const glm::ivec3 l = ijk - lo;
    return data[offset(l.x, l.y, l.z)];
  }
  // Value at a lattice index, or `outside` beyond the grid.
  T get(const glm::ivec3& ijk, T outside = T{}) const { return contains(ijk) ? at(ijk) : outside; }
};

using OccupancyGrid = DenseGrid<std::uint8_t>;  // 0 empty, 1 occupied

// The voxels of `g` whose six neighbours are all occupied too (beyond the grid counts
// as empty): one 6-neighbourhood erosion, the grid's core without its outer layer.
inline OccupancyGrid erodeOnce(const OccupancyGrid& g) {
  OccupancyGrid out(g.lo, g.dims, 0);
  for (int z = 1; z + 1 < g.dims.z; ++z)
    for (int y = 1; y + 1 < g.dims.y; ++y)
      for (int x = 1; x + 1 < g.dims.x; ++x)
        out.data[out.offset(x, y, z)] =
            g.data[g.offset(x, y, z)] && g.data[g.offset(x - 1, y, z)] && g.data[g.offset(x + 1, y, z)] &&
            g.data[g.offset(x, y - 1, z)] && g.data[g.offset(x, y + 1, z)] && g.data[g.offset(x, y, z - 1)] &&
            g.data[g.offset(x, y, z + 1)];
  return out;
}

// Calls f(ijk) for every lattice index that both grids cover (z outermost).
template <class A, class B, class F>
void forEachShared(const DenseGrid<A>& a, const DenseGrid<B>& b, F&& f) {
  const glm::ivec3 lo = glm::max(a.lo, b.lo);
  const glm::ivec3 hi = glm::min(a.lo + a.dims, b.lo + b.dims);
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) f(glm::ivec3(x, y, z));
}

}  // namespace voxscene
