// The non-learned box solver (`voxscene solve-boxes`): pairs pushed apart by volume,
// boxes pulled inside rectangular and L-shaped floors, hanging lamps left alone,
// shelves in 3D inside their structure, determinism, and the CLI round trip through
// `gt-result --anchors`.
#include <catch2/catch.hpp>

#include <random>

#include "test_boxes.h"
#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/layout/box_solver.h"
#include "voxscene/voxel/voxelize_job.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

using testbox::box;

AnchorScene room(Polygon2 floor, std::vector<Box> objects) {
  AnchorScene s;
  s.scene_id = "test-room";
  s.room_type = "bedroom";
  s.floor = std::move(floor);
  s.height = 2.8f;
  s.objects = std::move(objects);
  return s;
}

Polygon2 rectangle(float hx, float hz) { return {{-hx, -hz}, {hx, -hz}, {hx, hz}, {-hx, hz}}; }

// [0,4] x [0,2] and [0,2] x [0,4]: the notch [2,4] x [2,4] is outside, (2, 2) the reflex corner.
Polygon2 lShape() { return {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}}; }

std::array<glm::vec2, 4> footprintCorners(const Box& b) {
  std::array<glm::vec2, 4> out;
  int n = 0;
  for (const glm::vec3& c : b.corners())
    if (c.y < b.position.y) out[n++] = {c.x, c.z};
  return out;
}

float distance(glm::vec3 a, glm::vec3 b) { return glm::length(a - b); }

}  // namespace

TEST_CASE("box solver: the separating-axis tests", "[box_solver]") {
  const Box a = box("wardrobe", {0, 0.5f, 0}, {0.5f, 0.5f, 0.5f});
  // Overlapping footprints and y ranges: the least penetration (x: 0.5 + 0.25 - 0.6).
  CHECK(boxPenetration(a, box("nightstand", {0.6f, 0.25f, 0.1f}, {0.25f, 0.25f, 0.25f}), false) ==
        Approx(0.15f).margin(1e-6));
  // Axis-aligned bounding boxes overlap, the 45°-turned footprint does not (diagonal axis).
  const Box diamond = box("nightstand", {0.9f, 0.5f, 0.9f}, {0.3f, 0.3f, 0.3f}, static_cast<float>(M_PI / 4));
  CHECK(boxPenetration(a, diamond, false) == 0.f);
  // Same footprint, disjoint y ranges.
  CHECK(boxPenetration(a, box("ceiling_lamp", {0, 2.5f, 0}, {0.3f, 0.1f, 0.3f}), false) == 0.f);
  // Shelves: +Y is an axis too.
  const Box low = box("bowl", {0, 0.3f, 0}, {0.1f, 0.1f, 0.1f}), high = box("bowl", {0.05f, 0.48f, 0}, {0.1f, 0.1f, 0.1f});
  CHECK(boxPenetration(low, high, true) == Approx(0.02f).margin(1e-6));
  CHECK(boxPenetration(low, high, false) == Approx(0.15f).margin(1e-6));

  // Footprints against floors.
  CHECK(footprintOutside(box("bed", {1.9f, 0.3f, 0}, {0.3f, 0.3f, 0.3f}), rectangle(2, 2)) == Approx(0.2f).margin(1e-6));
  CHECK(footprintOutside(box("bed", {0, 0.3f, 0}, {0.3f, 0.3f, 0.3f}), rectangle(2, 2)) == 0.f);
  // In the arm beyond the lines of the reflex corner's edges: inside all the same.
  CHECK(footprintOutside(box("bed", {3, 0.3f, 1}, {0.4f, 0.3f, 0.4f}), lShape()) == 0.f);
  // Over the reflex corner, every footprint corner inside the floor: the corner pokes in.
  const Box across = box("bed", {2.05f, 0.3f, 2.05f}, {1.5f, 0.3f, 0.15f}, static_cast<float>(M_PI / 4));
  for (const glm::vec2& c : footprintCorners(across)) CHECK(pointInPolygon(lShape(), c));
  CHECK(footprintOutside(across, lShape()) > 0.f);
}

TEST_CASE("box solver: two overlapping cubes end apart, the smaller moved more", "[box_solver]") {
  const Box big = box("wardrobe", {0, 0.5f, 0}, {0.5f, 0.5f, 0.5f});
  const Box small = box("nightstand", {0.6f, 0.25f, 0.1f}, {0.25f, 0.25f, 0.25f});
  AnchorScene s = room(rectangle(3, 3), {big, small});
  const BoxSolverStats st = solveBoxes(s);
  CHECK(st.overlaps_before == 1);
  CHECK(st.overlaps_after == 0);
  CHECK(st.converged == 1);
  CHECK(st.moved == 2);
  CHECK(boxPenetration(s.objects[0], s.objects[1], false) == 0.f);
  // Pushed along x (least penetration), the volumes 1 and 1/8 sharing the move 1/9 : 8/9.
  const float moved_big = distance(s.objects[0].position, big.position);
  const float moved_small = distance(s.objects[1].position, small.position);
  CHECK(moved_small == Approx(8 * moved_big).epsilon(1e-4));
  CHECK(moved_big + moved_small == Approx(0.15f + BoxSolverOptions{}.gap).epsilon(1e-4));
  CHECK(s.objects[0].position.x < big.position.x);
  CHECK(s.objects[1].position.x > small.position.x);
  CHECK(s.objects[1].position.z == small.position.z);
  CHECK(s.objects[1].position.y == small.position.y);
  // Only positions change.
  CHECK(s.objects[1].size == small.size);
  CHECK(s.objects[1].angle == small.angle);
  CHECK(s.objects[1].category == "nightstand");

  // Turned boxes: apart by the oriented test, not the bounding boxes.
  AnchorScene t = room(rectangle(3, 3), {box("bed", {0, 0.3f, 0}, {0.8f, 0.3f, 1.0f}, 0.7f),
                                         box("desk", {0.7f, 0.4f, 0.5f}, {0.6f, 0.4f, 0.3f}, -0.3f)});
  REQUIRE(boxPenetration(t.objects[0], t.objects[1], false) > 0.f);
  CHECK(solveBoxes(t).converged == 1);
  CHECK(boxPenetration(t.objects[0], t.objects[1], false) == 0.f);
  CHECK(t.objects[0].angle == 0.7f);
  CHECK(t.objects[1].angle == -0.3f);
}

TEST_CASE("box solver: a box half outside a rectangular floor ends inside", "[box_solver]") {
  const Box out = box("wardrobe", {1.9f, 1.0f, 0.4f}, {0.3f, 1.0f, 0.6f});
  const Box corner = box("cabinet", {-1.95f, 0.4f, -1.9f}, {0.4f, 0.4f, 0.3f}, 0.5f);
  AnchorScene s = room(rectangle(2, 2), {out, corner});
  const BoxSolverStats st = solveBoxes(s);
  CHECK(st.outside_before == 2);
  CHECK(st.outside_after == 0);
  CHECK(st.converged == 1);
  for (const Box& b : s.objects) {
    CHECK(footprintOutside(b, s.floor) == 0.f);
    for (const glm::vec2& c : footprintCorners(b)) CHECK(pointInPolygon(s.floor, c));
  }
  // Straight back across the wall it crossed, by what was outside (0.2) and the gap.
  CHECK(s.objects[0].position.x == Approx(2 - 0.3f - BoxSolverOptions{}.gap).margin(1e-5));
  CHECK(s.objects[0].position.z == out.position.z);
  CHECK(s.objects[0].position.y == out.position.y);
  CHECK(s.objects[1].angle == 0.5f);
}

TEST_CASE("box solver: the bounds step alone moves boxes inside and leaves overlaps", "[box_solver]") {
  const Box out = box("wardrobe", {1.9f, 1.0f, 0.4f}, {0.3f, 1.0f, 0.6f});
  const Box a = box("cabinet", {0.f, 0.4f, 0.f}, {0.4f, 0.4f, 0.3f});
  const Box b = box("cabinet", {0.3f, 0.4f, 0.f}, {0.4f, 0.4f, 0.3f});  // overlaps a
  AnchorScene s = room(rectangle(2, 2), {out, a, b});
  CHECK(pullInsideBounds(s) == 1);
  CHECK(footprintOutside(s.objects[0], s.floor) == 0.f);
  CHECK(s.objects[0].position.x == Approx(2 - 0.3f - BoxSolverOptions{}.gap).margin(1e-5));
  CHECK(s.objects[1].position == a.position);  // the pair is not pushed apart
  CHECK(s.objects[2].position == b.position);
  CHECK(pullInsideBounds(s) == 0);  // inside stays put
  // A wardrobe flush against the wall, its yaw 6 degrees off: a corner pokes through,
  // the centre is right. Squared within 10 degrees it is inside: turned, not moved;
  // with no squaring it is moved off the wall by the corner's poke.
  const Box turned = box("wardrobe", {2 - 0.3f, 1.0f, 0.f}, {0.3f, 1.0f, 0.6f}, glm::radians(6.f));
  AnchorScene t = room(rectangle(2, 2), {turned});
  CHECK(footprintOutside(turned, t.floor) > 0.05f);
  AnchorScene squared = t;
  CHECK(pullInsideBounds(squared, {}, glm::radians(10.f)) == 1);
  CHECK(squared.objects[0].position.x == Approx(turned.position.x).margin(1e-6));
  CHECK(squared.objects[0].position.z == Approx(turned.position.z).margin(1e-6));
  CHECK(squared.objects[0].angle == Approx(0.f).margin(1e-6));
  CHECK(footprintOutside(squared.objects[0], t.floor) < 1e-5f);
  // Inside already: its yaw is the planner's still.
  AnchorScene inside = room(rectangle(2, 2), {box("wardrobe", {1.f, 1.0f, 0.f}, {0.3f, 1.0f, 0.6f}, glm::radians(6.f))});
  CHECK(pullInsideBounds(inside, {}, glm::radians(10.f)) == 0);
  CHECK(inside.objects[0].angle == glm::radians(6.f));
  CHECK(pullInsideBounds(t) == 1);
  CHECK(t.objects[0].position.x < turned.position.x - 0.05f);
  // Out by 10 cm and turned: moved by the 10 cm only.
  AnchorScene out10 = room(rectangle(2, 2), {box("wardrobe", {2 - 0.2f, 1.0f, 0.f}, {0.3f, 1.0f, 0.6f}, glm::radians(-6.f))});
  CHECK(pullInsideBounds(out10, {}, glm::radians(10.f)) == 1);
  CHECK(out10.objects[0].position.x == Approx(2 - 0.3f - BoxSolverOptions{}.gap).margin(1e-4));
}

TEST_CASE("box solver: an L-shaped floor", "[box_solver]") {
  // In the upper arm, reaching into the notch across the edge x = 2.
  const Box notch = box("wardrobe", {2.2f, 1.0f, 3.0f}, {0.4f, 1.0f, 0.3f});
  // Deep in the lower arm, on the outer side of the line x = 2: must not move.
  const Box arm = box("bed", {3.0f, 0.3f, 1.0f}, {0.4f, 0.3f, 0.4f});
  // Beyond the outer wall z = 0.
  const Box wall = box("cabinet", {1.0f, 0.4f, 0.1f}, {0.3f, 0.4f, 0.3f});
  AnchorScene s = room(lShape(), {notch, arm, wall});
  const BoxSolverStats st = solveBoxes(s);
  CHECK(st.outside_before == 2);
  CHECK(st.outside_after == 0);
  CHECK(st.overlaps_after == 0);
  CHECK(st.converged == 1);
  for (const Box& b : s.objects) {
    CHECK(footprintOutside(b, s.floor) == 0.f);
    for (const glm::vec2& c : footprintCorners(b)) CHECK(pointInPolygon(s.floor, c));
  }
  // Moved along the inward normal of the violated edge (-x), not across the notch.
  CHECK(s.objects[0].position.x == Approx(2 - 0.4f - BoxSolverOptions{}.gap).margin(1e-5));
  CHECK(s.objects[0].position.z == notch.position.z);
  CHECK(s.objects[1].position == arm.position);
  CHECK(s.objects[2].position.z == Approx(0.3f + BoxSolverOptions{}.gap).margin(1e-5));
  CHECK(s.objects[2].position.x == wall.position.x);

  // Across the reflex corner with every footprint corner inside: the corner pokes into
  // it; the desk slides back along its short axis (0.15 + 0.05·√2 = 0.22) to clear it.
  const Box across = box("desk", {2.05f, 0.4f, 2.05f}, {1.5f, 0.4f, 0.15f}, static_cast<float>(M_PI / 4));
  AnchorScene t = room(lShape(), {across});
  CHECK(solveBoxes(t).converged == 1);
  CHECK(footprintOutside(t.objects[0], t.floor) == 0.f);
  const glm::vec3 moved = t.objects[0].position - across.position;
  CHECK(moved.x == Approx(-(0.15f + 0.05f * std::sqrt(2.f) + BoxSolverOptions{}.gap) / std::sqrt(2.f)).margin(1e-4));
  CHECK(moved.z == Approx(moved.x).margin(1e-5));
  // The reflex corner is now outside the footprint, on the floor's side of it.
  const glm::vec3 l = t.objects[0].toLocal({2.f, 0.4f, 2.f});
  CHECK(l.z >= 0.15f);
}

TEST_CASE("box solver: a lamp above a bed is not moved", "[box_solver]") {
  const Box bed = box("double_bed", {0, 0.3f, 0}, {0.9f, 0.3f, 1.0f});
  const Box lamp = box("ceiling_lamp", {0.1f, 2.6f, 0.2f}, {0.3f, 0.1f, 0.3f});
  const Box pendant = box("pendant_lamp", {-0.3f, 2.3f, 0.0f}, {0.2f, 0.3f, 0.2f});
  const Box nightstand = box("nightstand", {1.0f, 0.25f, -0.8f}, {0.25f, 0.25f, 0.2f});
  AnchorScene s = room(rectangle(3, 3), {bed, lamp, pendant, nightstand});
  const BoxSolverStats st = solveBoxes(s);
  // The nightstand against the bed is pushed off it...
  CHECK(st.overlaps_before == 2);  // bed-nightstand and lamp-pendant (their y ranges meet)
  CHECK(st.converged == 1);
  CHECK(s.objects[3].position != nightstand.position);
  CHECK(boxPenetration(s.objects[0], s.objects[3], false) == 0.f);
  // ...the lamps, well above the bed, only against each other, never because of the bed.
  CHECK(boxPenetration(s.objects[1], s.objects[2], false) == 0.f);
  CHECK(s.objects[1].position.y == lamp.position.y);
  CHECK(s.objects[2].position.y == pendant.position.y);

  AnchorScene alone = room(rectangle(3, 3), {bed, lamp});
  CHECK(solveBoxes(alone).moved == 0);
  CHECK(alone.objects[0].position == bed.position);
  CHECK(alone.objects[1].position == lamp.position);
}

TEST_CASE("box solver: shelves separate items in 3D inside the structure's box", "[box_solver]") {
  AnchorScene s;
  s.scene_id = "test-shelf";
  s.room_type = "shelf";
  s.height = 1.2f;
  AnchorStructure st;
  st.category = "largeshelf";
  st.mesh = "shelf_body.obj";
  st.box = box("largeshelf", {0, 0.5f, 0}, {0.5f, 0.5f, 0.2f});
  s.structure.push_back(st);
  const Box low = box("bowl", {0, 0.3f, 0}, {0.1f, 0.1f, 0.1f});
  const Box high = box("jar", {0.05f, 0.48f, 0}, {0.1f, 0.1f, 0.1f});
  const Box edge = box("cup", {0.45f, 0.2f, 0.15f}, {0.1f, 0.05f, 0.1f});
  s.objects = {low, high, edge};
  const BoxSolverStats stats = solveBoxes(s);
  CHECK(stats.overlaps_before == 1);
  CHECK(stats.outside_before == 1);
  CHECK(stats.converged == 1);
  // Apart along y (least penetration: 0.02), equal volumes sharing it, x and z unchanged.
  CHECK(boxPenetration(s.objects[0], s.objects[1], true) == 0.f);
  CHECK(s.objects[0].position.y == Approx(0.3f - (0.02f + BoxSolverOptions{}.gap) / 2).margin(1e-5));
  CHECK(s.objects[1].position.y == Approx(0.48f + (0.02f + BoxSolverOptions{}.gap) / 2).margin(1e-5));
  CHECK(s.objects[0].position.x == low.position.x);
  CHECK(s.objects[1].position.x == high.position.x);
  // Clamped into the shelf's box in x and z.
  CHECK(s.objects[2].position.x == Approx(0.5f - 0.1f - BoxSolverOptions{}.gap).margin(1e-5));
  CHECK(s.objects[2].position.z == Approx(0.2f - 0.1f - BoxSolverOptions{}.gap).margin(1e-5));
  CHECK(s.objects[2].position.y == Approx(edge.position.y).margin(1e-6));
  // An item inside its bounds and apart from the others is left exactly where it was.
  AnchorScene kept = s;
  kept.objects = {low, edge, box("cup", {-0.2f, 0.6f, 0}, {0.1f, 0.05f, 0.1f})};
  solveBoxes(kept);
  CHECK(kept.objects[0].position == low.position);
  CHECK(kept.objects[2].position == glm::vec3(-0.2f, 0.6f, 0));
}

TEST_CASE("box solver: deterministic, and a crowded room ends clean", "[box_solver]") {
  static const char* kClasses[] = {"wardrobe", "nightstand", "desk", "cabinet", "armchair", "stool"};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-1.6f, 1.6f), half(0.1f, 0.35f), yaw(-3.1f, 3.1f);
  std::vector<Box> boxes;
  for (int i = 0; i < 10; ++i) {
    const glm::vec3 size(half(rng), half(rng), half(rng));
    boxes.push_back(box(kClasses[i % 6], {pos(rng), size.y, pos(rng)}, size, yaw(rng)));
  }
  AnchorScene a = room(rectangle(2, 2), boxes), b = a;
  BoxSolverOptions opt;
  opt.iterations = 200;
  const BoxSolverStats sa = solveBoxes(a, opt), sb = solveBoxes(b, opt);
  CHECK(sa.overlaps_before > 0);
  CHECK(sa.converged == 1);
  CHECK(sa.passes == sb.passes);
  CHECK(anchorsToJson({a}).dump() == anchorsToJson({b}).dump());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    CHECK(a.objects[i].position == b.objects[i].position);
    CHECK(a.objects[i].size == boxes[i].size);
    CHECK(a.objects[i].angle == boxes[i].angle);
    CHECK(a.objects[i].category == boxes[i].category);
    CHECK(a.objects[i].position.y == boxes[i].position.y);
    CHECK(footprintOutside(a.objects[i], a.floor) == 0.f);
    for (std::size_t j = i + 1; j < boxes.size(); ++j) CHECK(boxPenetration(a.objects[i], a.objects[j], false) < 1e-5f);
  }
  // Bad options.
  opt.iterations = 0;
  CHECK_THROWS_AS(solveBoxes(a, opt), ConfigError);
}

TEST_CASE("box solver: solve-boxes CLI round trip through gt-result --anchors", "[box_solver][cli]") {
  ScratchDir tmp("box_solver_cli");
  const std::string data = VOXSCENE_TEST_DATA;
  VoxelizeJobOptions vj;
  vj.front = data + "/front_tiny/house.json";
  vj.future = data + "/front_tiny/future";
  vj.out = tmp.path / "rooms";
  vj.threads = 1;
  REQUIRE(runVoxelizeJob(vj).rooms_written == 1);
  fs::path room_dir;
  for (const auto& e : fs::directory_iterator(vj.out))
    if (fs::exists(e.path() / "grid.vdb")) room_dir = e.path();
  REQUIRE(!room_dir.empty());

  // The room's own boxes, the second object dropped onto the first.
  const Json side = readJsonFile(room_dir / "objects.json");
  Json objects = Json::array();
  for (const auto& o : side.at("objects")) {
    Json a = o.at("box");
    a["category"] = o.at("category");
    objects.push_back(a);
  }
  REQUIRE(objects.size() >= 2);
  objects[1]["position"][0] = objects[0]["position"][0];
  objects[1]["position"][2] = objects[0]["position"][2];
  const Json scene = {{"scene_id", side.at("scene_id")}, {"room_type", side.at("room_type")},
                      {"floor", side.at("floor")},       {"height", side.at("height")},
                      {"structure", Json::array()},      {"objects", objects}};
  const fs::path in = tmp.path / "planner.json", out = tmp.path / "solved" / "solved.json";
  writeJsonFileAtomic(in, Json{{"format", "voxscene-anchors"}, {"version", 1}, {"scenes", Json::array({scene})}});
  const AnchorScene before = readAnchors(in).at(0);
  {
    AnchorScene s = before;
    REQUIRE(solveBoxes(s).overlaps_before >= 1);
  }

  CliResult r = runVoxscene("solve-boxes --anchors " + in.string() + " --out " + out.string() + " --iterations 80");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("\"converged\":1") != std::string::npos);
  // Written under a temporary name and renamed: nothing else beside it.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out.parent_path())) names.push_back(e.path().filename().string());
  CHECK(names == std::vector<std::string>{"solved.json"});
  const AnchorScene after = readAnchors(out).at(0);
  CHECK(after.scene_id == before.scene_id);
  CHECK(after.floor == before.floor);
  REQUIRE(after.objects.size() == before.objects.size());
  for (std::size_t i = 0; i < after.objects.size(); ++i) {
    CHECK(after.objects[i].category == before.objects[i].category);
    CHECK(after.objects[i].angle == Approx(before.objects[i].angle).margin(1e-6));
    CHECK(after.objects[i].size.x == Approx(before.objects[i].size.x).margin(1e-6));
    CHECK(after.objects[i].size.y == Approx(before.objects[i].size.y).margin(1e-6));
    CHECK(after.objects[i].size.z == Approx(before.objects[i].size.z).margin(1e-6));
    CHECK(footprintOutside(after.objects[i], after.floor) < 1e-5f);
    for (std::size_t j = i + 1; j < after.objects.size(); ++j)
      CHECK(boxPenetration(after.objects[i], after.objects[j], false) < 1e-5f);
  }
  CHECK(glm::length(after.objects[1].position - before.objects[1].position) > 0.01f);

  // gt-result takes it as the anchors of the room, object by object.
  r = runVoxscene("gt-result --grid " + vj.out.string() + " --anchors " + out.string() + " --out " +
                  (tmp.path / "res").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  const ResultScene res = readResultObjects(tmp.path / "res" / room_dir.filename() / "objects.json");
  REQUIRE(res.objects.size() == after.objects.size());
  for (std::size_t i = 0; i < res.objects.size(); ++i) {
    CHECK(res.objects[i].category == after.objects[i].category);
    CHECK(glm::length(res.objects[i].anchor.position - after.objects[i].position) < 1e-5f);
  }

  // Bad input: one line naming the file and the field, non-zero exit, no output.
  const fs::path missing = tmp.path / "missing.json", none = tmp.path / "none.json";
  r = runVoxscene("solve-boxes --anchors " + missing.string() + " --out " + none.string());
  CHECK(r.code != 0);
  CHECK(r.output.find("missing.json") != std::string::npos);
  Json bad = scene;
  bad["objects"][1].erase("size");
  const fs::path bad_file = tmp.path / "bad.json";
  writeJsonFileAtomic(bad_file, Json{{"format", "voxscene-anchors"}, {"version", 1}, {"scenes", Json::array({bad})}});
  r = runVoxscene("solve-boxes --anchors " + bad_file.string() + " --out " + none.string());
  CHECK(r.code != 0);
  CHECK(r.output.find("bad.json") != std::string::npos);
  CHECK(r.output.find("size") != std::string::npos);
  r = runVoxscene("solve-boxes --anchors " + in.string() + " --out " + none.string() + " --iterations 0");
  CHECK(r.code != 0);
  CHECK(r.output.find("--iterations") != std::string::npos);
  CHECK(!fs::exists(none));
}
