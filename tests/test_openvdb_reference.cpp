// The OpenVDB reference of bench/voxelize_bench.cpp on analytic cubes. Compiled only when
// the bench library is linked into the suite (bench/CMakeLists.txt adds its include dir).
#if __has_include("openvdb_reference.h")
#include <catch2/catch.hpp>

#include "openvdb_reference.h"

using namespace voxscene;

namespace {

// Axis-aligned box [lo, hi]; `open_top` drops the two +Z triangles.
Mesh boxMesh(glm::vec3 lo, glm::vec3 hi, bool open_top = false) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (int t = 0; t < 12; ++t) {
    if (open_top && (t == 2 || t == 3)) continue;
    m.triangles.emplace_back(f[t][0], f[t][1], f[t][2]);
    m.triangle_material.push_back(-1);
  }
  return m;
}

OccupancyGrid run(bench::ReferenceMethod m, const Mesh& mesh, const Lattice& lat, float band,
                  bench::ReferenceStats* st) {
  glm::ivec3 lo, dims;
  bench::defaultBox(mesh, lat, &lo, &dims);
  return bench::referenceOccupancy(m, mesh, lat, band, lo, dims, st);
}

}  // namespace

TEST_CASE("OpenVDB reference: unit cube on an 8-voxel lattice", "[bench]") {
  // Cube [0,1]³, s = 1/8: 8³ voxel centres inside; the shell one voxel out has centres at
  // 0.5 (faces), 0.707 (edges) and 0.866 (corners) voxels from the cube.
  const Mesh cube = boxMesh(glm::vec3(0.f), glm::vec3(1.f));
  Lattice lat;
  lat.voxel_size = 0.125f;
  lat.origin = glm::vec3(0.f);
  for (auto m : {bench::ReferenceMethod::UdfFlood, bench::ReferenceMethod::LevelSetInterior}) {
    INFO(bench::toString(m));
    bench::ReferenceStats st;
    const OccupancyGrid g = run(m, cube, lat, 0.87f, &st);
    CHECK(g.lo == glm::ivec3(-1));
    CHECK(g.dims == glm::ivec3(11));  // index 8 holds the face x = 1, plus the margin
    CHECK(bench::countSolid(g) == 1000);
    CHECK(st.solid_voxels == 1000);
    // Corners drop out below 0.866.
    CHECK(bench::countSolid(run(m, cube, lat, 0.8f, nullptr)) == 992);
  }
}

TEST_CASE("OpenVDB reference: the flood fill leaks into an open box", "[bench]") {
  const Mesh open = boxMesh(glm::vec3(0.f), glm::vec3(1.f), /*open_top=*/true);
  Lattice lat;
  lat.voxel_size = 0.125f;
  bench::ReferenceStats st;
  const OccupancyGrid g = run(bench::ReferenceMethod::UdfFlood, open, lat, 0.87f, &st);
  CHECK(st.interior_voxels == 0);
  CHECK(st.solid_voxels == st.band_voxels);
  CHECK(st.solid_voxels < 1000);
}

TEST_CASE("OpenVDB reference: overlap across different boxes", "[bench]") {
  OccupancyGrid a({0, 0, 0}, {2, 1, 1}, 1);  // voxels x = 0, 1
  OccupancyGrid b({1, 0, 0}, {2, 1, 1}, 1);  // voxels x = 1, 2
  const bench::Overlap o = bench::overlap(a, b);
  CHECK(o.both == 1);
  CHECK(o.either == 3);
  CHECK(o.iou() == Approx(1.0 / 3.0));
  CHECK(bench::overlap(OccupancyGrid{}, OccupancyGrid{}).iou() == 1.0);
}
#endif
