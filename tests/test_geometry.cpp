#include <algorithm>

#include <catch2/catch.hpp>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/geometry/squaring.h"

using namespace voxscene;

TEST_CASE("yaw follows the ATISS convention", "[geometry]") {
  const float a = 0.3f;
  const glm::vec3 p(1.f, 2.f, 3.f);
  const glm::vec3 q = yawMatrix(a) * p;
  CHECK(q.x == Approx(std::cos(a) * 1.f + std::sin(a) * 3.f));
  CHECK(q.y == Approx(2.f));
  CHECK(q.z == Approx(-std::sin(a) * 1.f + std::cos(a) * 3.f));
  CHECK(yawFromMatrix(yawMatrix(a)) == Approx(a));
  CHECK(wrapAngle(static_cast<float>(M_PI)) == Approx(-M_PI));
  CHECK(wrapAngle(static_cast<float>(3 * M_PI / 2)) == Approx(-M_PI / 2));
}

TEST_CASE("a yaw near a wall's is squared with it, a square one not turned", "[geometry]") {
  const Polygon2 room = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  const float ten = glm::radians(10.f);
  for (float deg : {6.f, -6.f, 84.f, 96.f, 186.f, -93.f}) {
    const float a = glm::radians(deg);
    const std::vector<float> t = squaringTurns(a, room, ten);
    REQUIRE(t.size() == 1);
    CHECK(std::abs(t[0]) <= ten);
    // The turned box's +X lies along x or z.
    const glm::vec3 axis = yawMatrix(a + t[0]) * glm::vec3(1, 0, 0);
    CHECK(std::min(std::abs(axis.x), std::abs(axis.z)) == Approx(0.f).margin(1e-5));
  }
  CHECK(squaringTurns(0.f, room, ten).empty());                      // square already
  CHECK(squaringTurns(glm::radians(90.f), room, ten).empty());       // so is a quarter turn
  CHECK(squaringTurns(glm::radians(30.f), room, ten).empty());       // too far
  CHECK(squaringTurns(glm::radians(6.f), room, 0.f).empty());        // turns off
  // Square with one wall of a room that has a slanted one: no turn toward the slant.
  const Polygon2 slanted = {{0, 0}, {4, 0}, {4, 3}, {0.5f, 3.3f}};
  CHECK(squaringTurns(0.f, slanted, ten).empty());
  // 3 degrees off the square walls: their turn, and the two slanted edges', smallest first.
  const std::vector<float> some = squaringTurns(glm::radians(3.f), slanted, ten);
  REQUIRE(some.size() == 3);
  CHECK(std::is_sorted(some.begin(), some.end(), [](float a, float b) { return std::abs(a) < std::abs(b); }));
  CHECK(std::count_if(some.begin(), some.end(), [](float t) { return std::abs(std::abs(t) - glm::radians(3.f)) < 1e-5f; }) == 1);
}

TEST_CASE("box round-trips points and contains its corners", "[geometry]") {
  Box b{{1.f, 0.5f, -2.f}, {0.5f, 0.5f, 1.f}, 1.2f, "bed"};
  const glm::vec3 p(0.3f, 0.7f, -1.5f);
  const glm::vec3 r = b.toWorld(b.toLocal(p));
  CHECK(r.x == Approx(p.x));
  CHECK(r.z == Approx(p.z));
  for (const auto& c : b.corners()) CHECK(b.contains(c, 1e-4f));
  CHECK_FALSE(b.contains(b.position + glm::vec3(0.f, 0.6f, 0.f)));
}

TEST_CASE("polygons are normalised and tested", "[geometry]") {
  Polygon2 cw = {{0, 0}, {0, 2}, {2, 2}, {2, 0}, {0, 0}};
  Polygon2 p = normalisePolygon(cw);
  CHECK(p.size() == 4);
  CHECK(signedArea(p) == Approx(4.0));
  CHECK(pointInPolygon(p, {1.f, 1.f}));
  CHECK_FALSE(pointInPolygon(p, {3.f, 1.f}));
  CHECK(isSimplePolygon(p));
  CHECK_FALSE(isSimplePolygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
}
