#include <catch2/catch.hpp>

#include "test_meshes.h"
#include "test_scratch.h"
#include <filesystem>
#include <fstream>

#include "voxscene/error.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/voxel/voxelizer.h"

using namespace voxscene;

namespace {
std::size_t countSolid(const OccupancyGrid& g) {
  std::size_t n = 0;
  for (auto c : g.data) n += c;
  return n;
}
// Lattice of unit voxels at the origin: voxel ijk spans [ijk, ijk+1).
const Lattice kUnit{1.f, glm::vec3(0.f)};
}  // namespace

TEST_CASE("closed cube voxelises to exactly its voxels", "[voxel]") {
  // Faces at 0.4 and 3.6: voxel centres 0.5..3.5 are within 0.1 (surface) or inside;
  // the next centres out (-0.5, 4.5) are 0.9 > b = 0.87 away.
  const Mesh cube = testmesh::box({0.4f, 0.4f, 0.4f}, {3.6f, 3.6f, 3.6f});
  VoxelizeStats st;
  const OccupancyGrid g = voxelizeMesh(cube, kUnit, {}, &st);
  CHECK(countSolid(g) == 64);
  CHECK(st.surface_voxels == 56);  // 4^3 - 2^3 interior
  CHECK(st.enclosed_voxels == 8);
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) CHECK(g.get({x, y, z}) == 1);
  CHECK(g.get({-1, 0, 0}) == 0);
  CHECK(g.get({4, 0, 0}) == 0);
  // Border of the result is always empty (one voxel of margin).
  CHECK(g.contains(g.lo));
  CHECK(g.at(g.lo) == 0);
}

TEST_CASE("hole filling alone makes a closed cube solid, off, it stays a shell", "[voxel]") {
  const Mesh cube = testmesh::box({0.4f, 0.4f, 0.4f}, {5.6f, 5.6f, 5.6f});
  VoxelizeOptions opt;
  opt.parity = false;
  CHECK(countSolid(voxelizeMesh(cube, kUnit, opt)) == 216);
  opt.hole_fill = false;
  CHECK(countSolid(voxelizeMesh(cube, kUnit, opt)) == 216 - 64);
  opt.parity = true;  // parity alone also fills a closed mesh
  CHECK(countSolid(voxelizeMesh(cube, kUnit, opt)) == 216);
}

TEST_CASE("open box: the flood fill leaks, parity rescues the interior", "[voxel]") {
  // Five faces of a 6-voxel box, the top (+Y) missing: an opening 5 voxels wide.
  const Mesh open = testmesh::box({0.4f, 0.4f, 0.4f}, {5.6f, 5.6f, 5.6f}, /*skip_face=*/3);
  VoxelizeOptions opt;
  opt.parity = false;
  VoxelizeStats st;
  const std::size_t shell = countSolid(voxelizeMesh(open, kUnit, opt, &st));
  CHECK(st.enclosed_voxels == 0);
  CHECK(shell == 216 - 4 * 4 * 5);  // walls and bottom, open top layer interior empty
  opt.parity = true;
  const OccupancyGrid g = voxelizeMesh(open, kUnit, opt, &st);
  // Rays along Y go through the opening (odd count: abstain); X and Z agree: inside.
  CHECK(countSolid(g) == 216);
  CHECK(st.parity_voxels == 80);
}

TEST_CASE("a narrow slit is closed by the band and then filled", "[voxel]") {
  // A box whose top face is missing only over a 1-voxel-wide strip.
  Mesh m = testmesh::box({0.4f, 0.4f, 0.4f}, {5.6f, 5.6f, 5.6f}, /*skip_face=*/3);
  m.append(testmesh::quadY(5.6f, {0.4f, 0.4f}, {2.5f, 5.6f}));
  m.append(testmesh::quadY(5.6f, {3.5f, 0.4f}, {5.6f, 5.6f}));
  VoxelizeOptions opt;
  opt.parity = false;
  VoxelizeStats st;
  CHECK(countSolid(voxelizeMesh(m, kUnit, opt, &st)) == 216);
  CHECK(st.enclosed_voxels == 64);
}

TEST_CASE("a thin plate keeps exactly one layer, and is never lost", "[voxel]") {
  // A zero-thickness plate through the centre plane y = 2.5 of a layer of voxels.
  const Mesh plate = testmesh::quadY(2.5f, {0.4f, 0.4f}, {3.6f, 1.6f});
  const OccupancyGrid g = voxelizeMesh(plate, kUnit);
  CHECK(countSolid(g) == 4 * 2);
  for (int z = 0; z < 2; ++z)
    for (int x = 0; x < 4; ++x) CHECK(g.get({x, 2, z}) == 1);
  // Off the centre plane the band (b = 0.87) takes both neighbouring layers.
  const Mesh plate2 = testmesh::quadY(2.9f, {0.4f, 0.4f}, {3.6f, 1.6f});
  CHECK(countSolid(voxelizeMesh(plate2, kUnit)) == 2 * 4 * 2);
  // A thin leg much narrower than a voxel survives.
  const Mesh leg = testmesh::box({1.45f, 0.f, 1.45f}, {1.55f, 4.f, 1.55f});
  const OccupancyGrid gl = voxelizeMesh(leg, kUnit);
  for (int y = 0; y < 4; ++y) CHECK(gl.get({1, y, 1}) == 1);
}

TEST_CASE("the lattice origin and voxel size are respected", "[voxel]") {
  const Lattice lat{0.5f, glm::vec3(-1.f, 0.f, 2.f)};
  // Voxel centres x = -0.75, -0.25; y = 0.25, 0.75; z = 2.25, 2.75 lie 0.05 m inside the
  // faces; the next ones out are 0.45 m = 0.9 voxel away (> b).
  const Mesh cube = testmesh::box({-0.8f, 0.2f, 2.2f}, {-0.2f, 0.8f, 2.8f});
  const OccupancyGrid g = voxelizeMesh(cube, lat);
  CHECK(countSolid(g) == 8);
  CHECK(g.get({0, 0, 0}) == 1);  // centre (-0.75, 0.25, 2.25)
  CHECK(g.get({1, 1, 1}) == 1);
}

TEST_CASE("bad meshes: empty gives an empty grid, NaN is a clear error", "[voxel]") {
  CHECK(voxelizeMesh(Mesh{}, kUnit).size() == 0);
  Mesh bad = testmesh::box({0.f, 0.f, 0.f}, {1.f, 1.f, 1.f});
  bad.vertices[0].x = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_AS(voxelizeMesh(bad, kUnit), FormatError);
}

TEST_CASE("OBJ with a NaN vertex is a FormatError naming the line", "[voxel][io]") {
  ScratchDir scratch("voxelizer_nan_obj");
  const auto path = scratch.path / "nan.obj";
  {
    std::ofstream f(path);
    f << "v 0 0 0\nv 1 0 0\nv 0 nan 1\nf 1 2 3\n";
  }
  CHECK_THROWS_WITH(readObj(path), Catch::Contains("line 3") && Catch::Contains("'nan' is not a finite number"));
}
