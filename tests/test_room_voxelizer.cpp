#include <catch2/catch.hpp>

#include <filesystem>

#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/voxel/room_voxelizer.h"
#include "voxscene/voxel/vdb_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {
SceneObject cubeObject(glm::vec3 lo, glm::vec3 hi, const std::string& cls) {
  SceneObject o;
  o.category = cls;
  o.model_id = cls + "-inline";
  o.mesh = std::make_shared<Mesh>(testmesh::box(lo, hi));
  o.box.position = 0.5f * (lo + hi);
  o.box.size = 0.5f * (hi - lo);
  o.box.category = cls;
  return o;
}
const std::vector<std::string> kVocab = {"double_bed", "nightstand"};
}  // namespace

TEST_CASE("two overlapping cubes: the larger bounding volume wins, ids are exclusive", "[voxel]") {
  RoomScene scene;
  scene.scene_id = "overlap";
  scene.room_type = "bedroom";
  scene.floor = {{0.f, 0.f}, {10.f, 0.f}, {10.f, 10.f}, {0.f, 10.f}};
  scene.height = 5.f;
  // Voxel i spans [i, i+1): the nightstand covers indices 3..4 (x, z) and 0..1 (y),
  // the bed 1..3 on every axis. Listed first, the nightstand must still lose the 2
  // shared voxels (x = z = 3, y = 0..1) to the bed's larger bounding volume.
  scene.objects.push_back(cubeObject({3.4f, 0.4f, 3.4f}, {4.6f, 1.6f, 4.6f}, "nightstand"));
  scene.objects.push_back(cubeObject({1.4f, 0.4f, 1.4f}, {3.6f, 2.6f, 3.6f}, "double_bed"));
  VoxelConfig cfg;
  cfg.voxel_size = 1.f;
  const RoomGrid rg = voxelizeRoom(scene, cfg, kVocab, 1);
  const InstanceGrid& g = rg.grid;
  REQUIRE(rg.objects.size() == 2);
  CHECK(rg.objects[1].solid_voxels == 27);
  CHECK(rg.objects[0].solid_voxels == 8);
  CHECK(rg.objects[1].voxels == 27);
  CHECK(rg.objects[0].voxels == 8 - 2);
  CHECK(g.id({3, 0, 3}) == 2);
  CHECK(g.id({4, 0, 4}) == 1);
  CHECK(g.class_names[static_cast<std::size_t>(g.cls({3, 0, 3}))] == "double_bed");
  CHECK(g.class_names[static_cast<std::size_t>(g.cls({4, 1, 4}))] == "nightstand");
  CHECK(g.count(1) + g.count(2) == 27 + 6);
}

TEST_CASE("structure is everything outside the floor polygon, up to the height", "[voxel]") {
  RoomScene scene;
  scene.scene_id = "lroom";
  // An L: a 4x4 square with the [2,4]x[2,4] quarter cut away.
  scene.floor = {{0.f, 0.f}, {4.f, 0.f}, {4.f, 2.f}, {2.f, 2.f}, {2.f, 4.f}, {0.f, 4.f}};
  scene.height = 3.f;
  VoxelConfig cfg;
  cfg.voxel_size = 1.f;
  const RoomGrid rg = voxelizeRoom(scene, cfg, kVocab, 1);
  const InstanceGrid& g = rg.grid;
  // Grid: one wall voxel around the plan (x, z in [-1, 4]), floor to ceiling (y in [0, 2]).
  CHECK(g.lo() == glm::ivec3(-1, 0, -1));
  CHECK(g.dims() == glm::ivec3(6, 3, 6));
  // 36 columns, 12 inside the L -> 24 outside x 3 layers.
  CHECK(rg.structure_voxels == 24 * 3);
  CHECK(g.id({0, 0, 0}) == InstanceGrid::kFree);
  CHECK(g.id({3, 1, 3}) == InstanceGrid::kStructure);
  CHECK(g.id({-1, 2, 0}) == InstanceGrid::kStructure);
  CHECK_FALSE(g.contains({-1, 3, 0}));  // above the ceiling
  CHECK(g.class_names[static_cast<std::size_t>(g.cls({3, 1, 3}))] == "structure");
}

TEST_CASE("instance grids round-trip through OpenVDB", "[voxel][io]") {
  RoomScene scene;
  scene.scene_id = "rt";
  scene.floor = {{0.f, 0.f}, {6.f, 0.f}, {6.f, 6.f}, {0.f, 6.f}};
  scene.height = 4.f;
  scene.objects.push_back(cubeObject({1.4f, 0.4f, 1.4f}, {4.6f, 3.6f, 4.6f}, "double_bed"));
  VoxelConfig cfg;
  cfg.voxel_size = 0.5f;
  const RoomGrid rg = voxelizeRoom(scene, cfg, kVocab, 1);
  ScratchDir scratch("room_voxelizer_vdb");
  const fs::path path = scratch.path / "rt.vdb";
  writeInstanceGridVdb(path, rg.grid, {{"scene_id", "rt"}});
  std::map<std::string, std::string> extra;
  const InstanceGrid back = readInstanceGridVdb(path, &extra);
  CHECK(extra["scene_id"] == "rt");
  CHECK(back.lo() == rg.grid.lo());
  CHECK(back.dims() == rg.grid.dims());
  CHECK(back.lattice().voxel_size == 0.5f);
  CHECK(back.class_names == rg.grid.class_names);
  CHECK(back.ids().data == rg.grid.ids().data);
  CHECK(back.classes().data == rg.grid.classes().data);
}

TEST_CASE("occupancy grids round-trip through OpenVDB", "[voxel][io]") {
  const Lattice lat{0.25f, glm::vec3(1.f, 2.f, 3.f)};
  const OccupancyGrid occ = voxelizeMesh(testmesh::box({1.1f, 2.1f, 3.1f}, {1.9f, 2.6f, 3.4f}), lat);
  ScratchDir scratch("room_voxelizer_occ");
  const fs::path path = scratch.path / "occ.vdb";
  writeOccupancyVdb(path, occ, lat);
  Lattice back_lat;
  const OccupancyGrid back = readOccupancyVdb(path, &back_lat);
  CHECK(back.lo == occ.lo);
  CHECK(back.dims == occ.dims);
  CHECK(back.data == occ.data);
  CHECK(back_lat.origin == lat.origin);
}
