#include "voxscene/voxel/room_voxelizer.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <thread>

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "voxscene/error.h"
#include "voxscene/util/cores.h"
#include "voxscene/util/limits.h"

namespace voxscene {

VoxelizeOptions voxelizeOptions(const VoxelConfig& cfg) {
  VoxelizeOptions o;
  o.surface_band = cfg.surface_band;
  o.parity = cfg.parity;
  o.hole_fill = cfg.hole_fill;
  return o;
}

namespace {

std::int16_t classIndex(const std::vector<std::string>& names, const std::string& cls, const std::string& where) {
  auto it = std::find(names.begin(), names.end(), cls);
  if (it == names.end()) throw FormatError(where + ": category '" + cls + "' is not in the class vocabulary");
  return static_cast<std::int16_t>(it - names.begin());
}

}  // namespace

RoomGrid voxelizeRoom(const RoomScene& scene, const VoxelConfig& cfg, const std::vector<std::string>& vocabulary,
                      int threads, const Aabb* extra_bounds) {
  const float s = cfg.voxel_size;
  const float height = scene.height > 0.f ? scene.height : cfg.default_room_height;

  // Bounds: the floor plan up to the ceiling, and every mesh (objects may poke out).
  Aabb bounds;
  for (const auto& p : scene.floor) {
    bounds.add(glm::vec3(p.x, 0.f, p.y));
    bounds.add(glm::vec3(p.x, height, p.y));
  }
  std::vector<Mesh> object_meshes(scene.objects.size()), structure_meshes(scene.structure.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    object_meshes[i] = scene.objects[i].worldMesh();
    bounds.add(object_meshes[i].bounds());
  }
  for (std::size_t i = 0; i < scene.structure.size(); ++i) {
    structure_meshes[i] = scene.structure[i].worldMesh();
    bounds.add(structure_meshes[i].bounds());
  }
  if (extra_bounds && !extra_bounds->empty()) {
    bounds.add(extra_bounds->lo);
    bounds.add(extra_bounds->hi);
  }
  if (bounds.empty()) throw FormatError(scene.scene_id + ": no floor and no geometry to voxelise");

  // Lattice with y = 0 on a voxel boundary (the floor). Rooms get one voxel of wall
  // around the floor plan and end at the ceiling; shelves one free voxel all around.
  Lattice lattice;
  lattice.voxel_size = s;
  lattice.origin = glm::vec3(0.f);
  const bool room = !scene.floor.empty();
  {
    // Before any integer conversion: absurd bounds must not overflow, nor allocate.
    const glm::dvec3 cells = (glm::dvec3(bounds.hi) - glm::dvec3(bounds.lo)) / static_cast<double>(s) + 3.0;
    char span[128];
    std::snprintf(span, sizeof span, ": the room's grid (%.4g x %.4g x %.4g m at voxel size %g m)",
                  bounds.hi.x - bounds.lo.x, bounds.hi.y - bounds.lo.y, bounds.hi.z - bounds.lo.z, s);
    checkGridBudget(cells.x, cells.y, cells.z, 8.0, scene.scene_id + span);
  }
  const glm::ivec3 lo = glm::ivec3(glm::floor(bounds.lo / s)) - glm::ivec3(1, room ? 0 : 1, 1);
  const glm::ivec3 hi = glm::ivec3(glm::ceil(bounds.hi / s)) - glm::ivec3(0, room ? 1 : 0, 0);

  RoomGrid out;
  out.grid = InstanceGrid(lattice, lo, hi - lo + 1);
  out.grid.class_names = vocabulary;
  out.grid.class_names.push_back(kStructureClass);
  const auto structure_cls = static_cast<std::int16_t>(vocabulary.size());
  InstanceGrid& g = out.grid;

  // Structure: outside the floor polygon, up to the room height.
  if (!scene.floor.empty()) {
    const glm::ivec3 d = g.dims();
    for (int z = 0; z < d.z; ++z)
      for (int x = 0; x < d.x; ++x) {
        const glm::vec3 c = lattice.centre(lo + glm::ivec3(x, 0, z));
        if (pointInPolygon(scene.floor, glm::vec2(c.x, c.z))) continue;
        for (int y = 0; y < d.y; ++y) {
          const glm::ivec3 ijk = lo + glm::ivec3(x, y, z);
          if (lattice.centre(ijk).y < height) g.set(ijk, InstanceGrid::kStructure, structure_cls);
        }
      }
  }
  const VoxelizeOptions opt = voxelizeOptions(cfg);
  for (std::size_t i = 0; i < scene.structure.size(); ++i) {
    const auto& so = scene.structure[i];
    const std::int16_t cls =
        std::find(vocabulary.begin(), vocabulary.end(), so.category) != vocabulary.end()
            ? classIndex(vocabulary, so.category, scene.scene_id)
            : structure_cls;
    g.writeExclusive(voxelizeMesh(structure_meshes[i], lattice, opt), InstanceGrid::kStructure, cls);
  }
  out.structure_voxels = g.count(InstanceGrid::kStructure);

  // Objects: voxelise in parallel, write back in priority order.
  const std::size_t n = scene.objects.size();
  std::vector<std::int16_t> cls(n);
  out.objects.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& o = scene.objects[i];
    const std::string where = scene.scene_id + ": object " + std::to_string(i) + " (" + o.model_id + ")";
    cls[i] = classIndex(vocabulary, o.category, where);
    out.objects[i] = {static_cast<int>(i), o.category, o.model_id, o.box, 0, 0};
    if (object_meshes[i].empty()) spdlog::warn("{}: no mesh, nothing voxelised", where);
  }
  std::vector<OccupancyGrid> occ(n);
  {
    const int nthreads = threadsOr(threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(nthreads));
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) { occ[i] = voxelizeMesh(object_meshes[i], lattice, opt); });
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return scene.objects[a].box.volume() > scene.objects[b].box.volume();
  });
  for (std::size_t i : order) {
    for (auto c : occ[i].data) out.objects[i].solid_voxels += c;
    out.objects[i].voxels = g.writeExclusive(occ[i], static_cast<std::int32_t>(i + 1), cls[i]);
  }
  return out;
}

}  // namespace voxscene
