#include <catch2/catch.hpp>

#include <filesystem>

#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/eval/evaluate.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/render/image.h"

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

// A bedroom "room-a" under `root` whose objects all use `cube` (cube.obj), on `floor`.
void writeCubeRoom(const fs::path& root, const Mesh& cube, const Polygon2& floor, std::vector<ResultObject> objects) {
  const fs::path scene_dir = root / "room-a";
  fs::create_directories(scene_dir);
  writeObj(scene_dir / "cube.obj", cube);
  ResultScene s;
  s.scene_id = "room-a";
  s.room_type = "bedroom";
  s.floor = floor;
  s.objects = std::move(objects);
  writeResultObjects(scene_dir / "objects.json", s);
}

// Evaluation of the folders under `root` at pitch 0.1 on one thread.
EvaluateOptions atPitchTenth(const fs::path& root) {
  EvaluateOptions opt;
  opt.results = root;
  opt.pitch = 0.1f;
  opt.threads = 1;
  return opt;
}
}  // namespace

TEST_CASE("evaluate: two coinciding cubes, one shifted out of the floor", "[eval]") {
  ScratchDir scratch("evaluate_cubes");
  const fs::path& root = scratch.path;
  // A cube covering exactly 10^3 voxels of pitch 0.1 (faces 0.04 m off the centre planes).
  writeCubeRoom(root, testmesh::box({0.04f, 0.04f, 0.04f}, {0.96f, 0.96f, 0.96f}),
                {{0.f, 0.f}, {2.f, 0.f}, {2.f, 2.f}, {0.f, 2.f}},
                {placedAt(0, glm::vec3(0.f)), placedAt(1, glm::vec3(0.f)), placedAt(2, glm::vec3(1.5f, 0.f, 0.f))});
  const EvaluateResult r = evaluateResults(atPitchTenth(root));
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
}

TEST_CASE("evaluate: lattice_origin moves the evaluation's lattice (another scorer's phase)", "[eval]") {
  ScratchDir scratch("evaluate_phase");
  // Two cubes whose faces are 12 cm apart (x = 0.94 and 1.06): at pitch 0.1 and origin 0
  // no voxel is within the band of both; moved half a voxel in x, one is.
  writeCubeRoom(scratch.path, testmesh::box({0.04f, 0.04f, 0.04f}, {0.94f, 0.96f, 0.96f}),
                {{0.f, 0.f}, {3.f, 0.f}, {3.f, 2.f}, {0.f, 2.f}},
                {placedAt(0, glm::vec3(0.f)), placedAt(1, glm::vec3(1.02f, 0.f, 0.f))});
  EvaluateOptions opt = atPitchTenth(scratch.path);
  const EvaluateResult at_zero = evaluateResults(opt);
  CHECK(at_zero.scenes.at(0).I_p == 0.0);
  opt.lattice_origin = glm::vec3(0.05f, 0.f, 0.f);
  const EvaluateResult moved = evaluateResults(opt);
  CHECK(moved.scenes.at(0).I_p > 0.0);
  // metrics.json says how it was scored: the two differ in their record.
  CHECK(moved.toJson().at("provenance").at("lattice_origin") == Json{0.05f, 0.f, 0.f});
  CHECK(moved.provenance.at("pitch").get<double>() == Approx(0.1));
  CHECK(at_zero.provenance != moved.provenance);
}

TEST_CASE("evaluate: a folder without results is a clear error", "[eval]") {
  ScratchDir scratch("evaluate_empty");
  const fs::path& empty = scratch.path;
  EvaluateOptions opt;
  opt.results = empty;
  CHECK_THROWS_WITH(evaluateResults(opt), Catch::Contains("no result folder"));
}

TEST_CASE("evaluate --gt: per-scene and summary GT metrics against the folder of the same scene_id", "[eval][gt]") {
  ScratchDir scratch("evaluate_gt");
  const fs::path& root = scratch.path;
  ResultScene s;
  s.scene_id = "room-a";
  s.room_type = "bedroom";
  s.floor = {{0.f, 0.f}, {4.f, 0.f}, {4.f, 4.f}, {0.f, 4.f}};
  s.objects = {placedAt(0, glm::vec3(0.f)), placedAt(1, glm::vec3(2.f, 0.f, 0.f))};
  for (auto& o : s.objects) {
    Box b;
    b.position = glm::vec3((*o.matrix)[3]) + glm::vec3(0.5f);
    b.size = glm::vec3(0.46f);
    o.box = b;
  }
  for (const char* side : {"gen", "gt"}) {
    const fs::path dir = root / side / "room-a";
    fs::create_directories(dir);
    writeObj(dir / "cube.obj", testmesh::box({0.04f, 0.04f, 0.04f}, {0.96f, 0.96f, 0.96f}));
  }
  writeResultObjects(root / "gen" / "room-a" / "objects.json", s);
  // The truth: object 1 half a cube further along x, and another model.
  ResultScene t = s;
  t.objects[1] = placedAt(1, glm::vec3(2.5f, 0.f, 0.f));
  t.objects[1].asset->model_id = "true-cube";
  t.objects[1].box = s.objects[1].box;
  t.objects[1].box->position.x += 0.5f;
  writeResultObjects(root / "gt" / "room-a" / "objects.json", t);

  EvaluateOptions opt;
  opt.results = root / "gen";
  opt.gt = root / "gt";
  opt.pitch = 0.1f;
  opt.threads = 1;
  const EvaluateResult r = evaluateResults(opt);
  REQUIRE(r.scenes.size() == 1);
  REQUIRE(r.scenes[0].gt);
  const Json j = r.toJson();
  const Json& sc = j["scenes"][0];
  CHECK(sc["gt_iou"].get<double>() == Approx((1.0 + 1.0 / 3.0) / 2.0));
  CHECK(sc["gt_top1"].get<double>() == Approx(0.5));
  CHECK(sc["gt_centre_error"].get<double>() == Approx(0.25));
  CHECK(sc["gt_size_error"].get<double>() == Approx(0.0).margin(1e-6));
  CHECK(sc["gt_objects"].size() == 2);
  CHECK(j["summary"]["gt_iou"].get<double>() == Approx((1.0 + 1.0 / 3.0) / 2.0));
  CHECK(j["summary"]["gt_top1"].get<double>() == Approx(0.5));
  CHECK(j["summary"]["gt_missing"].get<int>() == 0);
}

namespace {
// The shelf of test_shelf_metrics.cpp as one OBJ: Ω_S = x [-0.5, 0.5], y [0, 1],
// z [-0.2, 0.2], open at +Z; plinth top 0.1, middle board y [0.5, 0.52].
Mesh shelfBoards() {
  Mesh m;
  m.append(testmesh::box({-0.48f, 0.f, -0.18f}, {0.48f, 0.1f, 0.2f}));
  m.append(testmesh::box({-0.48f, 0.5f, -0.18f}, {0.48f, 0.52f, 0.2f}));
  m.append(testmesh::box({-0.48f, 0.98f, -0.18f}, {0.48f, 1.f, 0.2f}));
  m.append(testmesh::box({-0.5f, 0.f, -0.2f}, {-0.48f, 1.f, 0.2f}));
  m.append(testmesh::box({0.48f, 0.f, -0.2f}, {0.5f, 1.f, 0.2f}));
  m.append(testmesh::box({-0.48f, 0.f, -0.2f}, {0.48f, 1.f, -0.18f}));
  return m;
}

ResultObject cupAt(int index, const glm::vec3& centre) {
  ResultObject o = placedAt(index, centre);
  o.category = "cup";
  o.anchor.size = glm::vec3(0.05f);
  o.asset = ResultAsset{"cup-1", "cup.obj", 1.f};
  return o;
}
}  // namespace

TEST_CASE("evaluate: shelf R_o, R_s, R_f and the LLM bundle", "[eval][shelf]") {
  ScratchDir scratch("evaluate_shelf");
  const fs::path& root = scratch.path;
  const fs::path dir = root / "results" / "shelf-0";
  fs::create_directories(dir);
  writeObj(dir / "shelf.obj", shelfBoards());
  writeObj(dir / "cup.obj", testmesh::box({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f}));
  ResultScene s;
  s.scene_id = "shelf-0";
  s.room_type = "shelf";
  s.voxel_size = 0.01f;
  s.height = 1.2f;
  ResultStructure st;
  st.box.position = {0.f, 0.5f, 0.f};
  st.box.size = {0.5f, 0.5f, 0.2f};
  st.box.category = "largeshelf";
  st.mesh = "shelf.obj";
  s.structure = {st};
  s.objects = {cupAt(0, {-0.25f, 0.2f, 0.f}),   // 5 cm above the plinth: floating
               cupAt(1, {0.25f, 0.15f, 0.f}),   // on the plinth
               cupAt(2, {0.f, 0.51f, 0.f})};    // through the middle board
  writeResultObjects(dir / "objects.json", s);

  EvaluateOptions opt;
  opt.results = root / "results";
  opt.threads = 1;
  opt.llm_bundle = root / "bundle";
  opt.bundle.image_size = 96;
  const EvaluateResult r = evaluateResults(opt);
  REQUIRE(r.scenes.size() == 1);
  const SceneMetrics& m = r.scenes[0];
  CHECK(m.evaluated == 3);
  CHECK(m.R_o == 0.0);
  CHECK(m.R_s == Approx(1.0 / 3.0));
  CHECK(m.R_f == Approx(1.0 / 3.0));
  CHECK(m.contained == 3);
  CHECK(r.summary["R_s"].get<double>() == Approx(1.0 / 3.0));
  CHECK(r.summary["R_f"].get<double>() == Approx(1.0 / 3.0));
  CHECK(r.summary["R_o"].get<double>() == 0.0);
  CHECK(!r.summary.contains("R_vo"));

  // The bundle: the render, the four blocks and the prompt.
  const fs::path b = root / "bundle" / "shelf-0";
  REQUIRE(m.llm_bundle == b.string());
  for (const char* f : {"front.png", "shelf.json", "contained_objects.json", "semantic_colors.json", "camera.json",
                        "prompt.txt"})
    CHECK(fs::is_regular_file(b / f));
  const Json objs = readJsonFile(b / "contained_objects.json");
  REQUIRE(objs.size() == 3);
  CHECK(objs[0]["category"] == "cup");
  CHECK(objs[0]["location"][1].get<double>() == Approx(0.2));
  CHECK(objs[0]["size"][0].get<double>() == Approx(0.05));
  CHECK(objs[0]["aabb"]["min"][1].get<double>() == Approx(0.15));
  const Json shelf = readJsonFile(b / "shelf.json");
  CHECK(shelf["opening_face"] == "z_max");
  CHECK(shelf["support_surface_heights"].size() >= 2);
  const Json colours = readJsonFile(b / "semantic_colors.json");
  CHECK(colours["categories"]["largeshelf"] == "#7A8285");
  CHECK(colours["categories"]["cup"] == "#3B7DF2");
  const Image img = readImage(b / "front.png");
  CHECK(img.width == 96);
  CHECK(img.count(parseHexColour("#3B7DF2", "test")) > 0);
  const std::string prompt = readFileBytes(b / "prompt.txt");
  CHECK_THAT(prompt, Catch::StartsWith("Task: You are given a single front-facing orthographic render of an "
                                       "extracted open-front shelf/cabinet."));
  CHECK_THAT(prompt, Catch::Contains("The shelf front/opening in the rendered frame is +Z, towards the camera (z_max "
                                     "face)."));
  CHECK_THAT(prompt, Catch::Contains("size is given as [x_half, y_half, z_half]"));
  CHECK_THAT(prompt, Catch::Contains("Camera/render metadata:\n```json\n"));
  CHECK(prompt.find('{' + std::string("llm_view}")) == std::string::npos);
  const Json index = readJsonFile(root / "bundle" / "index.json");
  CHECK(index["scenes"] == Json::array({"shelf-0"}));
}

TEST_CASE("evaluate: a shelf scene without its shelf mesh is reported, not evaluated", "[eval][shelf]") {
  ScratchDir scratch("evaluate_shelf_nomesh");
  const fs::path& root = scratch.path;
  const fs::path dir = root / "shelf-1";
  fs::create_directories(dir);
  writeObj(dir / "cup.obj", testmesh::box({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f}));
  ResultScene s;
  s.scene_id = "shelf-1";
  s.room_type = "shelf";
  ResultStructure st;
  st.box.position = {0.f, 0.5f, 0.f};
  st.box.size = {0.5f, 0.5f, 0.2f};
  st.box.category = "largeshelf";
  s.structure = {st};
  s.objects = {cupAt(0, {0.f, 0.15f, 0.f})};
  writeResultObjects(dir / "objects.json", s);
  EvaluateOptions opt;
  opt.results = dir;
  opt.threads = 1;
  const EvaluateResult r = evaluateResults(opt);
  CHECK(r.scenes.empty());
  CHECK(r.summary["failed"].get<int>() == 1);
}
