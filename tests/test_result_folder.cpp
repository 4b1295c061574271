// objects.json of result folders (docs/formats.md §5): round trips and validation.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "result_scene_sample.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"

namespace fs = std::filesystem;
using namespace voxscene;

namespace {

ResultScene sample() { return testing::sampleResultScene(); }

Json sampleJson() { return resultSceneToJson(sample()); }

// The sample with `edit` applied is refused with a message containing `fragment`.
template <class Edit>
void refuses(const std::string& fragment, Edit edit) {
  Json j = sampleJson();
  edit(j);
  INFO(j.dump());
  try {
    resultSceneFromJson(j, "objects.json");
    FAIL("accepted");
  } catch (const FormatError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("result objects.json: write, read back, same fields", "[result]") {
  ScratchDir scratch("result_roundtrip");
  const fs::path& d = scratch.path;
  writeResultObjects(d, sample());
  const Json raw = readJsonFile(d / "objects.json");
  CHECK(raw["format"] == "voxscene-result");
  CHECK(raw["version"] == 1);
  CHECK(raw["objects"][0]["matrix"][0][2] == Approx(1.f));  // row-major: r02
  CHECK(raw["objects"][0]["matrix"][0][3] == Approx(0.1f)); // tx
  CHECK(raw["objects"][0]["matrix"][3] == Json::array({0.0, 0.0, 0.0, 1.0}));
  CHECK_FALSE(raw["objects"][1].contains("asset"));
  const ResultScene r = readResultObjects(d);
  const ResultScene s = sample();
  CHECK(r.scene_id == s.scene_id);
  CHECK(r.room_type == s.room_type);
  CHECK(r.voxel_size == s.voxel_size);
  CHECK(r.floor == s.floor);
  CHECK(r.height == s.height);
  REQUIRE(r.objects.size() == 2);
  CHECK(r.objects[0].asset->model_id == "sh3d-bed1");
  CHECK(*r.objects[0].asset->score == Approx(0.83f));
  CHECK(*r.objects[0].matrix == *s.objects[0].matrix);
  CHECK(r.objects[0].box->size == s.objects[0].box->size);
  CHECK(*r.objects[0].voxels == 1234);
  CHECK(r.objects[1].status == ResultStatus::kRejected);
  CHECK(r.objects[1].reason == "outside the floor");
  CHECK_FALSE(r.objects[1].matrix.has_value());
  // Written twice: same bytes.
  CHECK(resultSceneToJson(r).dump() == resultSceneToJson(s).dump());
  CHECK(resolveResultPath(d, "cube.obj") == d / "cube.obj");
  CHECK(resolveResultPath(d / "objects.json", "/abs/x.obj") == fs::path("/abs/x.obj"));
}

TEST_CASE("result objects.json: validation names the field", "[result]") {
  ScratchDir scratch("result_validation");
  CHECK_NOTHROW(resultSceneFromJson(sampleJson(), "objects.json"));
  refuses("format", [](Json& j) { j["format"] = "voxscene-anchors"; });
  refuses("version", [](Json& j) { j["version"] = 2; });
  refuses("room_type", [](Json& j) { j["room_type"] = "kitchen"; });
  refuses("voxel_size", [](Json& j) { j["voxel_size"] = 0; });
  refuses("floor", [](Json& j) { j["floor"] = Json::array({{0, 0}, {1, 1}, {1, 0}, {0, 1}}); });  // a bow tie
  refuses("floor", [](Json& j) { j["floor"] = Json::array(); });
  Json shelf = sampleJson();  // shelves may have no floor
  shelf["floor"] = Json::array();
  shelf["room_type"] = "shelf";
  CHECK_NOTHROW(resultSceneFromJson(shelf, "objects.json"));
  refuses("objects[1].reason", [](Json& j) { j["objects"][1].erase("reason"); });
  refuses("objects[1].status", [](Json& j) { j["objects"][1]["status"] = "lost"; });
  refuses("repeated", [](Json& j) { j["objects"][1]["index"] = 0; });
  refuses("objects[0].matrix[3]", [](Json& j) { j["objects"][0]["matrix"][3][3] = 2; });
  refuses("objects[0].matrix[1]", [](Json& j) { j["objects"][0]["matrix"][1] = Json::array({1, 2, 3}); });
  refuses("objects[0].matrix", [](Json& j) { j["objects"][0].erase("matrix"); });
  refuses("objects[0].anchor.size", [](Json& j) { j["objects"][0]["anchor"]["size"][1] = -1; });
  refuses("objects[0].anchor.angle", [](Json& j) { j["objects"][0]["anchor"]["angle"] = "north"; });
  refuses("objects[0].voxels", [](Json& j) { j["objects"][0]["voxels"] = -3; });
  refuses("objects[0].asset", [](Json& j) { j["objects"][0]["asset"].erase("path"); });
  refuses("structure", [](Json& j) { j.erase("structure"); });
  refuses("structure[0].size", [](Json& j) {
    j["structure"] = Json::array({{{"category", "largeshelf"}, {"position", {0, 1, 0}}, {"size", {1, 1}}, {"angle", 0}}});
  });
  // Writing checks the same rules.
  ResultScene bad = sample();
  bad.objects[1].reason.clear();
  CHECK_THROWS_AS(writeResultObjects(scratch.path / "bad.json", bad), FormatError);
  CHECK_THROWS_AS(readResultObjects(scratch.path / "nonexistent" / "objects.json"), IoError);
}

TEST_CASE("boxFitMatrix puts a raw mesh's bounds onto a box", "[result]") {
  Aabb raw;
  raw.add({-1.f, 0.f, -2.f});
  raw.add({1.f, 2.f, 2.f});
  Box b{{3.f, 0.5f, 1.f}, {0.5f, 0.5f, 1.f}, 1.5707963f, "largeshelf"};
  const glm::mat4 m = boxFitMatrix(raw, b);
  const glm::vec3 hi = glm::vec3(m * glm::vec4(1.f, 2.f, 2.f, 1.f));
  // Local corner (+0.5, +0.5, +1) rotated by 90 degrees: x' = z, z' = -x.
  CHECK(hi.x == Approx(3.f + 1.f));
  CHECK(hi.y == Approx(1.f));
  CHECK(hi.z == Approx(1.f - 0.5f));
  const glm::vec3 c = glm::vec3(m * glm::vec4(0.f, 1.f, 0.f, 1.f));
  CHECK(c.x == Approx(3.f));
  CHECK(c.y == Approx(0.5f));
  CHECK(c.z == Approx(1.f));
}

TEST_CASE("result folders are found the same way for every reader, at any depth up to 3", "[result]") {
  ScratchDir tmp("find_results");
  auto result = [&](const fs::path& rel) {
    fs::create_directories(tmp.path / rel / "inner");  // a result folder's own folders are not searched
    std::ofstream(tmp.path / rel / "objects.json") << "{}";
    std::ofstream(tmp.path / rel / "inner" / "objects.json") << "{}";
  };
  result("bedroom/room-2");  // demo: OUT/<example>/<scene>
  result("bedroom/room-1");
  result("room-0");          // generate: OUT/<scene>
  result("tables/bedroom/ours/room-3");
  result("a/b/c/d/too-deep");
  fs::create_directories(tmp.path / "report" / "scenes");
  const std::vector<fs::path> found = findResultFolders(tmp.path);
  CHECK(found == std::vector<fs::path>{tmp.path / "bedroom/room-1", tmp.path / "bedroom/room-2", tmp.path / "room-0"});
  CHECK(findResultFolders(tmp.path / "tables").size() == 1);
  CHECK(findResultFolders(tmp.path / "room-0") == std::vector<fs::path>{tmp.path / "room-0"});
  CHECK_THROWS_WITH(findResultFolders(tmp.path / "report"), Catch::Contains("report") &&
                                                                 Catch::Contains("no result folder"));
}
