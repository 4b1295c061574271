#include <catch2/catch.hpp>

#include <filesystem>

#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/eval/gt_metrics.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// Faces 0.04 m off the voxel centre planes of pitch 0.1: a box covers exactly the voxels
// whose centres it contains. The unit cube [0.04, 0.96]^3 has 1000.
ComparedObject cube(int index, const glm::vec3& shift, const std::string& model = "m") {
  ComparedObject o;
  o.index = index;
  o.category = "nightstand";
  o.model_id = model;
  o.mesh = std::make_shared<const Mesh>(testmesh::box(glm::vec3(0.04f) + shift, glm::vec3(0.96f) + shift));
  Box b;
  b.position = glm::vec3(0.5f) + shift;
  b.size = glm::vec3(0.46f);
  o.box = b;
  return o;
}

GtMetrics compare(const std::vector<ComparedObject>& g, const std::vector<ComparedObject>& t) {
  return gtMetrics(g, t, Lattice{0.1f, glm::vec3(0.f)}, 1, "test");
}

}  // namespace

TEST_CASE("gt: an object identical to its ground truth has IoU 1 and no error", "[eval][gt]") {
  const GtMetrics m = compare({cube(0, glm::vec3(0.f))}, {cube(0, glm::vec3(0.f))});
  CHECK(m.pairs == 1);
  REQUIRE(m.iou());
  CHECK(*m.iou() == Approx(1.0));
  CHECK(*m.top1() == 1.0);
  CHECK(*m.centreError() == Approx(0.0).margin(1e-9));
  CHECK(*m.sizeError() == Approx(0.0).margin(1e-9));
  REQUIRE(m.chamfer());
  // The same surface: the sample spacing only, about half of sqrt(area / 4096) = 0.035 m.
  CHECK(*m.chamfer() < 0.025);
}

TEST_CASE("gt: a cube shifted by half its side has IoU 1/3", "[eval][gt]") {
  // Columns 0..9 against 5..14: 500 shared of 1500.
  const GtMetrics m = compare({cube(0, {0.5f, 0.f, 0.f})}, {cube(0, glm::vec3(0.f))});
  CHECK(*m.iou() == Approx(1.0 / 3.0));
  CHECK(*m.centreError() == Approx(0.5));
  CHECK(*m.sizeError() == Approx(0.0).margin(1e-9));
  REQUIRE(m.objects.size() == 1);
  CHECK(*m.objects[0].iou == Approx(1.0 / 3.0));
  REQUIRE(m.chamfer());
  CHECK(*m.chamfer() > 0.1);  // about 0.19: a sixth of each surface is 0.5 from the other
  CHECK(*m.chamfer() < 0.3);
}

TEST_CASE("gt: size error is the mean per-axis error of the full extents", "[eval][gt]") {
  ComparedObject g = cube(0, glm::vec3(0.f)), t = cube(0, glm::vec3(0.f));
  t.box->size = {0.46f, 0.21f, 0.46f};  // full height 0.42 against 0.92: 0.5 off on one axis
  t.box->position.y = 0.25f;
  const GtMetrics m = compare({g}, {t});
  CHECK(*m.sizeError() == Approx(0.5 / 3.0));
  CHECK(*m.centreError() == Approx(0.25));
}

TEST_CASE("gt: top-1 counts pairs whose retrieved model is the true one", "[eval][gt]") {
  std::vector<ComparedObject> gen = {cube(0, glm::vec3(0.f), "a"), cube(1, {2.f, 0.f, 0.f}, "b"),
                                     cube(2, {4.f, 0.f, 0.f}, "d"), cube(3, {6.f, 0.f, 0.f}, "e")};
  std::vector<ComparedObject> truth = {cube(0, glm::vec3(0.f), "a"), cube(1, {2.f, 0.f, 0.f}, "c"),
                                       cube(2, {4.f, 0.f, 0.f}, "d"), cube(3, {6.f, 0.f, 0.f}, "e")};
  gen[3].model_id.reset();  // not retrieved: not counted
  const GtMetrics m = compare(gen, truth);
  CHECK(m.top1_n == 3);
  CHECK(m.top1_hits == 2);
  CHECK(*m.top1() == Approx(2.0 / 3.0));
  CHECK(*m.iou() == Approx(1.0));
}

TEST_CASE("gt: matching by index, mismatches, gaps and unplaced objects are counted", "[eval][gt]") {
  std::vector<ComparedObject> gen = {cube(0, glm::vec3(0.f)), cube(1, {2.f, 0.f, 0.f}), cube(2, {4.f, 0.f, 0.f}),
                                     cube(7, {6.f, 0.f, 0.f})};
  gen[1].category = "wardrobe";  // truth says nightstand
  gen[2].placed = false;
  gen[2].mesh.reset();
  std::vector<ComparedObject> truth = {cube(0, glm::vec3(0.f)), cube(1, {2.f, 0.f, 0.f}), cube(2, {4.f, 0.f, 0.f}),
                                       cube(3, {6.f, 0.f, 0.f})};
  const GtMetrics m = compare(gen, truth);
  CHECK(m.pairs == 2);  // 0 and 2
  CHECK(m.unplaced == 1);
  CHECK(m.category_mismatch == 1);
  CHECK(m.missing_generated == 1);  // 3
  CHECK(m.extra_generated == 1);    // 7
  CHECK(m.iou_n == 1);
  CHECK(m.objects.size() == 1);
  // Repeated indices are an input error.
  gen[3].index = 0;
  CHECK_THROWS_AS(compare(gen, truth), FormatError);
}

TEST_CASE("gt: a true object without a mesh is compared as its box", "[eval][gt]") {
  ComparedObject t = cube(0, glm::vec3(0.f));
  t.mesh.reset();
  const GtMetrics m = compare({cube(0, glm::vec3(0.f))}, {t});
  CHECK(*m.iou() == Approx(1.0));  // the box is the same cube
  CHECK(m.objects[0].gt_from_box);
  CHECK(!m.chamfer());  // a box is not the true surface
  // Pooling two scenes sums the pairs.
  GtMetrics total = m;
  total += compare({cube(0, {0.5f, 0.f, 0.f})}, {cube(0, glm::vec3(0.f))});
  CHECK(total.iou_n == 2);
  CHECK(*total.iou() == Approx((1.0 + 1.0 / 3.0) / 2.0));
  const Json j = total.toJson(false);
  CHECK(j["gt_iou"].get<double>() == Approx((1.0 + 1.0 / 3.0) / 2.0));
  CHECK(!j.contains("gt_objects"));
}

TEST_CASE("gt: reading a ground-truth folder: own asset when it is the true model, else the box",
          "[eval][gt]") {
  ScratchDir scratch("gt_read");
  const fs::path& root = scratch.path;
  const fs::path dir = root / "gt" / "room-a";
  fs::create_directories(dir);
  writeObj(dir / "cube.obj", testmesh::box({-0.46f, -0.46f, -0.46f}, {0.46f, 0.46f, 0.46f}));
  ResultScene s;
  s.scene_id = "room-a";
  s.room_type = "bedroom";
  s.floor = {{0.f, 0.f}, {4.f, 0.f}, {4.f, 4.f}, {0.f, 4.f}};
  for (int i = 0; i < 2; ++i) {
    ResultObject o;
    o.index = i;
    o.category = "nightstand";
    o.anchor.position = o.anchor.size = glm::vec3(0.5f);
    o.box = o.anchor;
    o.asset = ResultAsset{i == 0 ? "true-model" : "retrieved-model", "cube.obj", 1.f};
    glm::mat4 m(1.f);
    m[3] = glm::vec4(0.5f, 0.5f, 0.5f, 1.f);
    o.matrix = m;
    s.objects.push_back(o);
  }
  Json j = resultSceneToJson(s);
  j["objects"][0]["gt_model_id"] = "true-model";
  j["objects"][1]["gt_model_id"] = "true-model";
  writeJsonFileAtomic(dir / "objects.json", j);

  const auto index = indexGtFolders(root / "gt");
  REQUIRE(index.count("room-a"));
  const auto objs = readGtObjects(index.at("room-a"), nullptr);
  REQUIRE(objs.size() == 2);
  CHECK(objs[0].mesh);                 // rule 1: its asset is the true model
  CHECK(objs[0].model_id == "true-model");
  CHECK_FALSE(objs[1].mesh);           // its asset is a retrieved one: the box instead
  CHECK(objs[1].model_id == "true-model");
  CHECK(objs[0].mesh->bounds().lo.x == Approx(0.04f));

  // Two folders with one scene_id are an error naming both.
  fs::create_directories(root / "gt" / "copy");
  fs::copy_file(dir / "objects.json", root / "gt" / "copy" / "objects.json");
  CHECK_THROWS_WITH(indexGtFolders(root / "gt"), Catch::Contains("also in"));
  CHECK_THROWS_AS(indexGtFolders(root / "nothing"), IoError);
}
