#include <catch2/catch.hpp>

#include <filesystem>

#include "test_boxes.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/retrieve/collision_aware.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {
IndexedAsset assetFromMesh(const std::string& id, const Mesh& m, const fs::path& dir) {
  IndexedAsset a;
  a.model_id = id;
  a.obj_path = dir / (id + ".obj");
  writeObj(a.obj_path, m);
  Aabb b;
  a.shape = voxelizeUnitShape(m, 16, VoxelizeOptions{}, &b);
  a.centre = b.centre();
  a.half_size = 0.5f * b.extent();
  return a;
}
}  // namespace

TEST_CASE("collision-aware choice takes the candidate that collides least", "[retrieve]") {
  ScratchDir scratch("collision_aware");
  const fs::path& dir = scratch.path;
  Mesh table;  // a 1 x 0.75 x 0.6 m table: top and four legs
  table.append(testmesh::box({0, 0.7f, 0}, {1, 0.75f, 0.6f}));
  for (float x : {0.f, 0.94f})
    for (float z : {0.f, 0.54f}) table.append(testmesh::box({x, 0, z}, {x + 0.06f, 0.7f, z + 0.06f}));
  const AssetIndex index = AssetIndex::fromAssets(
      {assetFromMesh("cube", testmesh::box({0, 0, 0}, {1, 1, 1}), dir),
       assetFromMesh("slab", testmesh::box({0, 0, 0}, {1, 0.75f, 0.6f}), dir), assetFromMesh("table", table, dir)},
      16);
  // A low cabinet (placed first: larger box) and a table over it; the table's best
  // ranked model is the solid slab, which would fill the cabinet's volume.
  const std::vector<RetrievalObject> objects = {
      {"cabinet", testbox::box("", {0, 0.25f, 0}, {0.5f, 0.25f, 0.5f}), UnitShape{}},
      {"table", testbox::box("", {0, 0.375f, 0}, {0.5f, 0.375f, 0.3f}), UnitShape{}}};
  std::vector<Placement> p(2);
  p[0].asset = 0;
  p[0].top = {{0, 1.0, 1.f}};
  p[1].asset = 1;
  p[1].top = {{1, 0.9, 1.f}, {2, 0.8, 1.f}};
  const CollisionAwareStats st = chooseCollisionAware(index, objects, p, 0.05f);
  CHECK(p[0].asset == 0);
  CHECK(p[1].asset == 2);  // the legged table: only its legs meet the cabinet
  CHECK(st.changed == 1);
  CHECK(st.shared_after < st.shared_before);
}
