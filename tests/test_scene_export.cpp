#include <catch2/catch.hpp>

#include <filesystem>

#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/io/gltf_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/scene_export.h"

using namespace voxscene;
namespace fs = std::filesystem;

TEST_CASE("floor polygons triangulate, L-shapes included", "[geometry]") {
  const Polygon2 l = {{0.f, 0.f}, {4.f, 0.f}, {4.f, 2.f}, {2.f, 2.f}, {2.f, 4.f}, {0.f, 4.f}};
  const auto tris = triangulatePolygon(l);
  REQUIRE(tris.size() == 4);
  double area = 0;
  for (const auto& t : tris) area += signedArea({l[t.x], l[t.y], l[t.z]});
  CHECK(area == Approx(12.0));  // every triangle counter-clockwise, none outside
  Polygon2 cw(l.rbegin(), l.rend());
  CHECK(triangulatePolygon(cw).size() == 4);
}

TEST_CASE("scene.glb re-reads with the same nodes, names and placement", "[retrieve][io]") {
  ScratchDir scratch("export_glb");
  const fs::path dir = scratch.path / "room";
  fs::create_directories(dir);
  writeObj(dir / "cube.obj", testmesh::box({-0.5f, 0.f, -0.5f}, {0.5f, 1.f, 0.5f}));
  ResultScene s;
  s.scene_id = "room";
  s.room_type = "bedroom";
  s.floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
  for (int i = 0; i < 2; ++i) {
    ResultObject o;
    o.index = i;
    o.category = i ? "wardrobe" : "nightstand";
    o.anchor.size = glm::vec3(0.5f);
    o.asset = ResultAsset{"cube", "cube.obj", 0.9f};
    glm::mat4 m(1.f);
    m[3] = glm::vec4(1.f + i, 0.f, -1.f, 1.f);
    o.matrix = m;
    s.objects.push_back(o);
  }
  ResultObject empty;
  empty.index = 2;
  empty.category = "desk";
  empty.anchor.size = glm::vec3(0.5f);
  empty.status = ResultStatus::kEmpty;
  empty.reason = "no voxel survived";
  s.objects.push_back(empty);
  writeResultObjects(dir / "objects.json", s);

  const SceneExportReport rep = exportSceneGlb(dir);
  CHECK(rep.objects == 2);
  CHECK(rep.floor);
  const auto nodes = readGltf(dir / "scene.glb");
  REQUIRE(nodes.size() == 3);
  CHECK(nodes[0].name == "0_nightstand");
  CHECK(nodes[1].name == "1_wardrobe");
  CHECK(nodes[2].name == "floor");
  // Meshes already in the room frame: identity node transform, vertices moved.
  CHECK(nodes[1].transform == glm::mat4(1.f));
  const Aabb b = nodes[1].mesh.bounds();
  CHECK(b.lo.x == Approx(1.5f));
  CHECK(b.hi.x == Approx(2.5f));
  CHECK(b.lo.z == Approx(-1.5f));
  CHECK(nodes[2].mesh.triangles.size() == 2);
}

TEST_CASE("scene.glb export names the missing asset", "[retrieve][io]") {
  ScratchDir scratch("export_missing");
  const fs::path& dir = scratch.path;
  ResultScene s;
  s.scene_id = "x";
  s.room_type = "shelf";
  ResultObject o;
  o.category = "cup";
  o.anchor.size = glm::vec3(0.05f);
  o.asset = ResultAsset{"gone", "gone/raw_model.obj", std::nullopt};
  o.matrix = glm::mat4(1.f);
  s.objects.push_back(o);
  writeResultObjects(dir / "objects.json", s);
  CHECK_THROWS_WITH(exportSceneGlb(dir), Catch::Contains("gone/raw_model.obj"));
  CHECK_FALSE(fs::exists(dir / "scene.glb"));
}
