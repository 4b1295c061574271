#include <catch2/catch.hpp>

#include "test_meshes.h"
#include "voxscene/eval/geometry_metrics.h"

using namespace voxscene;

// Faces 0.04 m from the voxel centre planes (pitch 0.1, band 0.087 m): a box covers
// exactly the voxels whose centres it contains.
TEST_CASE("I_p and OR: identical cubes collide fully, disjoint ones not at all", "[eval]") {
  const Mesh a = testmesh::box({0.04f, 0.04f, 0.04f}, {0.96f, 0.96f, 0.96f});
  auto solids = solidVoxelSets({a, a}, 0.1f, 1);
  const std::size_t v = voxelCount(solids[0]);
  CHECK(v == 1000);
  CollisionMetrics m = collisionMetrics(solids);
  CHECK(m.pairs == 1);
  CHECK(m.I_p == Approx(1.0));
  CHECK(m.OR == Approx(1.0).epsilon(1e-6));  // v / (2v - v)

  Mesh b = testmesh::box({2.04f, 0.04f, 0.04f}, {2.96f, 0.96f, 0.96f});
  solids = solidVoxelSets({a, b}, 0.1f, 1);
  m = collisionMetrics(solids);
  CHECK(m.I_p == 0.0);
  CHECK(m.OR == 0.0);
  CHECK(m.colliding_pairs == 0);
}

TEST_CASE("I_p takes the larger share, OR counts the shared volume once", "[eval]") {
  // A 10x10x10-voxel cube and a 10x10x5 slab inside it: the slab is fully covered.
  const Mesh big = testmesh::box({0.04f, 0.04f, 0.04f}, {0.96f, 0.96f, 0.96f});
  const Mesh half = testmesh::box({0.04f, 0.04f, 0.04f}, {0.96f, 0.46f, 0.96f});
  const auto solids = solidVoxelSets({big, half}, 0.1f, 1);
  REQUIRE(voxelCount(solids[1]) == 500);
  const CollisionMetrics m = collisionMetrics(solids);
  CHECK(m.I_p == Approx(1.0));                 // max(500/1000, 500/500)
  CHECK(m.OR == Approx(500.0 / 1000.0));       // 500 / (1500 - 500)
}

TEST_CASE("R_o and R_vo: a cube half outside the floor", "[eval]") {
  const Polygon2 floor = {{0.f, 0.f}, {2.f, 0.f}, {2.f, 2.f}, {0.f, 2.f}};
  // x in [1.54, 2.46]: 5 of 10 voxel columns (centres 1.55..1.95) inside, 5 outside.
  const Mesh half_out = testmesh::box({1.54f, 0.04f, 0.54f}, {2.46f, 0.96f, 1.46f});
  const Mesh inside = testmesh::box({0.24f, 0.04f, 0.24f}, {0.76f, 0.56f, 0.76f});
  const auto solids = solidVoxelSets({half_out, inside}, 0.1f, 1);
  const FloorMetrics m = floorMetrics(solids, Lattice{0.1f, glm::vec3(0.f)}, floor, 0.02f);
  CHECK(m.objects_out == 1);
  CHECK(m.R_o == Approx(0.5));
  const double half_voxels = static_cast<double>(voxelCount(solids[0])) / 2.0;
  CHECK(static_cast<double>(m.voxels_out) == Approx(half_voxels));
  // A tolerance wider than the overhang brings everything back in.
  CHECK(floorMetrics(solids, Lattice{0.1f, glm::vec3(0.f)}, floor, 0.5f).R_o == 0.0);
  CHECK(distanceToPolygonBoundary(floor, {1.f, 1.f}) == Approx(1.f));
  CHECK(distanceToPolygonBoundary(floor, {3.f, 1.f}) == Approx(1.f));
}

TEST_CASE("I_p depends on the lattice's phase: faces 12 cm apart share a voxel only at some phases", "[eval]") {
  // Pitch 0.1, band 0.087 m: a voxel is solid where its centre is within the band of a
  // surface. Faces at x = 0.94 and 1.06: a voxel whose centre lies in [0.973, 1.027] is
  // within the band of both. With origin 0 the centres are 0.95 and 1.05: none shared.
  // Moved half a voxel (origin x = 0.05) one centre is 1.0: shared. Another scorer's
  // lattice may see a contact that ours does not.
  const Mesh a = testmesh::box({0.04f, 0.04f, 0.04f}, {0.94f, 0.96f, 0.96f});
  const Mesh b = testmesh::box({1.06f, 0.04f, 0.04f}, {1.96f, 0.96f, 0.96f});
  const CollisionMetrics ours = collisionMetrics(solidVoxelSets({a, b}, Lattice{0.1f, glm::vec3(0.f)}, 1));
  CHECK(ours.colliding_pairs == 0);
  const CollisionMetrics other =
      collisionMetrics(solidVoxelSets({a, b}, Lattice{0.1f, glm::vec3(0.05f, 0.f, 0.f)}, 1));
  CHECK(other.colliding_pairs == 1);
  CHECK(other.I_p > 0.0);
}
