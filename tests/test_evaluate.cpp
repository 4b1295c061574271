#include <catch2/catch.hpp>

#include <filesystem>

#include "test_meshes.h"
#include "voxscene/eval/evaluate.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {
ResultObject placedAt(int index, const glm::vec3& t) {
  ResultObject o;
  o.index = index;
  o.category = "nightstand";
  o.anchor.position = t;
  o.anchor.size = glm::vec3(0.46f);
  o.voxels = 100;
  o.asset = ResultAsset{"cube", "cube.obj", 1.f};
  glm::mat4 m(1.f);
  m[3] = glm::vec4(t, 1.f);
  o.matrix = m;
  return o;
}
}  // namespace

TEST_CASE("evaluate: two coinciding cubes, one shifted out of the floor", "[eval]") {
  const fs::path root = fs::temp_directory_path() / "voxscene_test_evaluate";
  fs::remove_all(root);
  // A cube covering exactly 10^3 voxels of pitch 0.1 (faces 0.04 m off the centre planes).
  const fs::path scene_dir = root / "room-a";
  fs::create_directories(scene_dir);
  writeObj(scene_dir / "cube.obj", testmesh::box({0.04f, 0.04f, 0.04f}, {0.96f, 0.96f, 0.96f}));
  ResultScene s;
  s.scene_id = "room-a";
  s.room_type = "bedroom";
  s.floor = {{0.f, 0.f}, {2.f, 0.f}, {2.f, 2.f}, {0.f, 2.f}};
  s.objects = {placedAt(0, glm::vec3(0.f)), placedAt(1, glm::vec3(0.f)), placedAt(2, glm::vec3(1.5f, 0.f, 0.f))};
  writeResultObjects(scene_dir / "objects.json", s);

  EvaluateOptions opt;
  opt.results = root;
  opt.pitch = 0.1f;
  opt.threads = 1;
  const EvaluateResult r = evaluateResults(opt);
  REQUIRE(r.scenes.size() == 1);
  const SceneMetrics& m = r.scenes[0];
  CHECK(m.evaluated == 3);
  // Pairs: (0,1) identical: s = 1; object 2 (x 1.54..2.46) touches neither.
  CHECK(m.I_p == Approx(1e3 * 1.0 / 3.0));
  // Shared 1000 of 3000: OR = 1000 / (3000 - 1000).
  CHECK(m.OR == Approx(1e3 * 0.5));
  // Object 2 spans x 1.5..2.5: half its voxels outside the 2 m floor.
  CHECK(m.R_o == Approx(1.0 / 3.0));
  CHECK(m.R_vo == Approx(500.0 / 3000.0));
  CHECK(r.summary["CD"].get<double>() == Approx(1.0 / 3.0));  // one model, three instances
  fs::remove_all(root);
}

TEST_CASE("evaluate: a folder without results is a clear error", "[eval]") {
  const fs::path empty = fs::temp_directory_path() / "voxscene_test_evaluate_empty";
  fs::create_directories(empty);
  EvaluateOptions opt;
  opt.results = empty;
  CHECK_THROWS_WITH(evaluateResults(opt), Catch::Contains("no result folder"));
}
