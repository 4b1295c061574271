#include "voxscene/voxel/solid_voxels.h"

#include <algorithm>
#include <thread>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "voxscene/util/cores.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

OccupancyGrid solidVoxels(const Mesh& mesh, const Lattice& lattice) {
  VoxelizeOptions opt;  // surface band + hole filling, as the paper evaluates
  opt.parity = false;
  return voxelizeMesh(mesh, lattice, opt);
}

OccupancyGrid shellVoxels(const Mesh& mesh, const Lattice& lattice) {
  VoxelizeOptions opt;
  opt.parity = opt.hole_fill = false;
  return voxelizeMesh(mesh, lattice, opt);
}

std::vector<OccupancyGrid> solidVoxelSets(const std::vector<Mesh>& meshes, const Lattice& lattice, int threads) {
  std::vector<OccupancyGrid> out(meshes.size());
  const int n = threadsOr(threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
  tbb::parallel_for(std::size_t(0), meshes.size(), [&](std::size_t i) { out[i] = solidVoxels(meshes[i], lattice); });
  return out;
}

std::vector<OccupancyGrid> solidVoxelSets(const std::vector<Mesh>& meshes, float pitch, int threads) {
  return solidVoxelSets(meshes, Lattice{pitch, glm::vec3(0.f)}, threads);
}

std::size_t voxelCount(const OccupancyGrid& a) {
  return static_cast<std::size_t>(std::count(a.data.begin(), a.data.end(), std::uint8_t(1)));
}

std::size_t intersectionCount(const OccupancyGrid& a, const OccupancyGrid& b) {
  std::size_t n = 0;
  forEachShared(a, b, [&](const glm::ivec3& p) { n += (a.at(p) && b.at(p)) ? 1 : 0; });
  return n;
}

}  // namespace voxscene
