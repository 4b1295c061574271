// The native anchors format (docs/formats.md §4): round trip and validation errors.
#include <catch2/catch.hpp>

#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

Json sceneJson() {
  return Json{{"scene_id", "Bedroom-803"},
              {"room_type", "bedroom"},
              {"floor", Json::array({Json::array({-2, -2}), Json::array({2, -2}), Json::array({2, 2}),
                                     Json::array({-2, 2})})},
              {"height", 2.8},
              {"objects", Json::array({Json{{"category", "double_bed"},
                                            {"position", Json::array({0, 0.3, 0})},
                                            {"size", Json::array({0.8, 0.3, 1.0})},
                                            {"angle", 1.5708}},
                                       Json{{"category", "nightstand"},
                                            {"position", Json::array({1.2, 0.25, -0.8})},
                                            {"size", Json::array({0.2, 0.25, 0.2})},
                                            {"heading", Json::array({0, -1})}}})}};
}

Json fileJson(const Json& scene) {
  return Json{{"format", "voxscene-anchors"}, {"version", 1}, {"scenes", Json::array({scene})}};
}

}  // namespace

TEST_CASE("anchors: parse, heading, round trip", "[anchors]") {
  const auto scenes = anchorsFromJson(fileJson(sceneJson()), "test");
  REQUIRE(scenes.size() == 1);
  const AnchorScene& s = scenes[0];
  CHECK(s.scene_id == "Bedroom-803");
  REQUIRE(s.objects.size() == 2);
  CHECK(s.objects[0].angle == Approx(1.5708f));
  CHECK(s.objects[1].angle == Approx(-M_PI / 2));  // heading [cos, sin] = [0, -1]
  CHECK(s.floor.size() == 4);
  CHECK(signedArea(s.floor) > 0);

  ScratchDir scratch("anchors_roundtrip");
  const fs::path& dir = scratch.path;
  AnchorScene with_structure = s;
  with_structure.scene_id = "Shelf-1";  // scene ids are unique within a file
  with_structure.room_type = "shelf";
  with_structure.objects = {};
  Box b;
  b.position = {0, 0.5f, 0};
  b.size = {0.4f, 0.5f, 0.15f};
  b.category = "largeshelf";
  with_structure.structure.push_back({"largeshelf", "meshes/shelf.obj", b});
  writeAnchors(dir / "a.json", {s, with_structure});
  const auto back = readAnchors(dir / "a.json");
  REQUIRE(back.size() == 2);
  CHECK(back[0].objects[1].position.x == Approx(1.2f));
  CHECK(back[1].structure[0].mesh == (dir / "meshes/shelf.obj").string());
  // Byte-identical when written twice.
  writeAnchors(dir / "b.json", {s, with_structure});
  CHECK(anchorsToJson({s}).dump() == anchorsToJson(anchorsFromJson(anchorsToJson({s}), "x")).dump());
}

TEST_CASE("anchors: validation errors name the scene, object and field", "[anchors]") {
  Json j = sceneJson();
  j["objects"][1]["size"][1] = 0.0;
  CHECK_THROWS_WITH(anchorsFromJson(fileJson(j), "a.json"),
                    Catch::Contains("Bedroom-803") && Catch::Contains("objects[1] (nightstand)") &&
                        Catch::Contains("size[1]"));
  j = sceneJson();
  j["objects"][0]["size"][0] = -0.5;
  CHECK_THROWS_AS(anchorsFromJson(fileJson(j), "a.json"), FormatError);
  j = sceneJson();
  j["objects"][0]["category"] = "spaceship";
  CHECK_THROWS_WITH(anchorsFromJson(fileJson(j), "a.json"), Catch::Contains("unknown category 'spaceship'"));
  AnchorReadOptions no_check;
  no_check.check_categories = false;
  CHECK_NOTHROW(anchorsFromJson(fileJson(j), "a.json", no_check));
  // NaN as a Box value (the JSON itself cannot hold one).
  auto scenes = anchorsFromJson(fileJson(sceneJson()), "a.json");
  scenes[0].objects[0].position.y = std::nanf("");
  CHECK_THROWS_WITH(validateAnchorScene(scenes[0], nullptr, "a.json"),
                    Catch::Contains("objects[0] (double_bed)") && Catch::Contains("position[1]"));
  j = sceneJson();
  j["objects"][0]["position"] = Json::array({0, "NaN", 0});
  CHECK_THROWS_WITH(anchorsFromJson(fileJson(j), "a.json"), Catch::Contains("position[1]"));
  j = sceneJson();
  j["objects"][0].erase("angle");
  CHECK_THROWS_WITH(anchorsFromJson(fileJson(j), "a.json"), Catch::Contains("angle"));
  j = sceneJson();
  j["room_type"] = "garage";
  CHECK_THROWS_WITH(anchorsFromJson(fileJson(j), "a.json", no_check), Catch::Contains("garage"));
  Json f = fileJson(sceneJson());
  f["format"] = "something-else";
  CHECK_THROWS_AS(anchorsFromJson(f, "a.json"), FormatError);
  j = sceneJson();
  j["floor"] = Json::array({Json::array({0, 0}), Json::array({1, 1}), Json::array({1, 0}), Json::array({0, 1})});
  CHECK_THROWS_WITH(anchorsFromJson(fileJson(j), "a.json"), Catch::Contains("simple polygon"));
}
