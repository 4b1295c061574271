#include <catch2/catch.hpp>

#include <cmath>

#include "test_meshes.h"
#include "voxscene/eval/surface_chamfer.h"

using namespace voxscene;

TEST_CASE("surface points lie on the mesh, weighted by area, the same for a seed", "[eval][chamfer]") {
  const Mesh cube = testmesh::box(glm::vec3(0.f), glm::vec3(1.f));
  const auto p = sampleSurface(cube, 2000, 7);
  REQUIRE(p.size() == 2000);
  for (const auto& q : p) {
    // On a face: inside the cube, one coordinate at 0 or 1.
    const float off = std::min({std::abs(q.x), std::abs(q.x - 1), std::abs(q.y), std::abs(q.y - 1), std::abs(q.z),
                                std::abs(q.z - 1)});
    CHECK(off < 1e-5f);
    CHECK(glm::all(glm::greaterThanEqual(q, glm::vec3(-1e-5f))));
    CHECK(glm::all(glm::lessThanEqual(q, glm::vec3(1.f + 1e-5f))));
  }
  CHECK(sampleSurface(cube, 2000, 7) == p);
  CHECK(sampleSurface(cube, 2000, 8) != p);
  CHECK(sampleSurface(Mesh{}, 10, 7).empty());

  // A quad of area 3 beside one of area 1: three in four points on the larger.
  Mesh two = testmesh::quadY(0.f, {0.f, 0.f}, {3.f, 1.f});
  two.append(testmesh::quadY(5.f, {0.f, 0.f}, {1.f, 1.f}));
  int low = 0;
  for (const auto& q : sampleSurface(two, 4000, 1)) low += q.y < 1.f;
  CHECK(low == Approx(3000).margin(120));  // 4 sigma of a binomial(4000, 0.75)
}

TEST_CASE("Chamfer distance is the mean of both mean nearest distances", "[eval][chamfer]") {
  // From (0,0,0): 1 to the nearest; from the others: 1 and 3. (1 + 2) / 2.
  const std::vector<glm::vec3> a = {{0.f, 0.f, 0.f}}, b = {{1.f, 0.f, 0.f}, {3.f, 0.f, 0.f}};
  REQUIRE(chamferDistance(a, b));
  CHECK(*chamferDistance(a, b) == Approx(1.5));
  CHECK(*chamferDistance(b, a) == Approx(1.5));
  CHECK(!chamferDistance(a, {}));
}

TEST_CASE("Chamfer distance of two parallel squares is their gap", "[eval][chamfer]") {
  const Mesh lo = testmesh::quadY(0.f, {0.f, 0.f}, {1.f, 1.f}), hi = testmesh::quadY(0.3f, {0.f, 0.f}, {1.f, 1.f});
  const auto cd = surfaceChamfer(lo, hi);
  REQUIRE(cd);
  CHECK(*cd == Approx(0.3).margin(0.005));  // the sample spacing adds a little
  // The same surface sampled twice: only the spacing remains (about half of sqrt(1 / 4096)).
  const auto same = surfaceChamfer(lo, lo);
  REQUIRE(same);
  CHECK(*same < 0.01);
  CHECK(!surfaceChamfer(lo, Mesh{}));
}
