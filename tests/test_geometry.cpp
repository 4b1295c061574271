#include <catch2/catch.hpp>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"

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
