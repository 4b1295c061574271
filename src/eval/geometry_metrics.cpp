#include "voxscene/eval/geometry_metrics.h"

#include <algorithm>
#include <thread>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

std::vector<OccupancyGrid> solidVoxelSets(const std::vector<Mesh>& meshes, float pitch, int threads) {
  const Lattice lattice{pitch, glm::vec3(0.f)};
  VoxelizeOptions opt;  // surface band + hole filling, as the paper evaluates
  opt.parity = false;
  std::vector<OccupancyGrid> out(meshes.size());
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
  tbb::parallel_for(std::size_t(0), meshes.size(), [&](std::size_t i) { out[i] = voxelizeMesh(meshes[i], lattice, opt); });
  return out;
}

std::size_t voxelCount(const OccupancyGrid& a) {
  return static_cast<std::size_t>(std::count(a.data.begin(), a.data.end(), std::uint8_t(1)));
}

std::size_t intersectionCount(const OccupancyGrid& a, const OccupancyGrid& b) {
  std::size_t n = 0;
  forEachShared(a, b, [&](const glm::ivec3& p) { n += (a.at(p) && b.at(p)) ? 1 : 0; });
  return n;
}

CollisionMetrics collisionMetrics(const std::vector<OccupancyGrid>& solids, double epsilon) {
  CollisionMetrics m;
  std::vector<std::size_t> sizes(solids.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < solids.size(); ++i) total += sizes[i] = voxelCount(solids[i]);
  double severity = 0, shared = 0;
  for (std::size_t i = 0; i < solids.size(); ++i)
    for (std::size_t j = i + 1; j < solids.size(); ++j) {
      ++m.pairs;
      const std::size_t inter = intersectionCount(solids[i], solids[j]);
      if (!inter) continue;
      ++m.colliding_pairs;
      shared += static_cast<double>(inter);
      severity += std::max(static_cast<double>(inter) / static_cast<double>(sizes[i]),
                           static_cast<double>(inter) / static_cast<double>(sizes[j]));
    }
  m.I_p = m.pairs ? severity / static_cast<double>(m.pairs) : 0.0;
  m.OR = shared / (static_cast<double>(total) - shared + epsilon);
  return m;
}

FloorMetrics floorMetrics(const std::vector<OccupancyGrid>& solids, const Lattice& lattice, const Polygon2& floor,
                          float eta) {
  FloorMetrics m;
  for (const auto& g : solids) {
    std::size_t out = 0;
    // Columns share their xz projection: test each column once.
    for (int z = 0; z < g.dims.z; ++z)
      for (int x = 0; x < g.dims.x; ++x) {
        std::size_t in_column = 0;
        for (int y = 0; y < g.dims.y; ++y) in_column += g.data[g.offset(x, y, z)];
        if (!in_column) continue;
        const glm::vec3 c = lattice.centre(g.lo + glm::ivec3(x, 0, z));
        const glm::vec2 q(c.x, c.z);
        const bool inside = pointInPolygon(floor, q) || distanceToPolygonBoundary(floor, q) <= eta;
        if (!inside) out += in_column;
        m.voxels += in_column;
      }
    m.voxels_out += out;
    m.objects_out += out ? 1 : 0;
  }
  m.R_o = solids.empty() ? 0.0 : static_cast<double>(m.objects_out) / static_cast<double>(solids.size());
  m.R_vo = m.voxels ? static_cast<double>(m.voxels_out) / static_cast<double>(m.voxels) : 0.0;
  return m;
}

}  // namespace voxscene
