// Simulation-ready scenes: collision compounds from solid voxels, walls, the settings'
// checks, the verdicts, and a result folder settled in MuJoCo through the binary
// (scene.xml loaded and stepped by MuJoCo itself, physics.json, the manifest, the
// settled copy), with the bad inputs that must end in one line and exit 1.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <random>

#include "test_cli_run.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/geometry/surface_in_box.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/physics/collision_boxes.h"
#include "voxscene/physics/mjcf_export.h"
#include "voxscene/physics/physics_scene.h"
#include "voxscene/physics/physics_settings.h"
#include "voxscene/physics/simulation.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// MuJoCo is a dependency of CI (scripts/setup.sh installs it); elsewhere a build without
// it skips the engine's tests with a warning.
bool engineOrSkip() {
  if (physicsEngineAvailable()) return true;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true") FAIL("CI's build has no MuJoCo (scripts/setup.sh installs libmujoco-dev)");
  WARN("built without MuJoCo: the simulation itself is not tested");
  return false;
}

double boxVolume(const CollisionBox& b) { return 8.0 * b.half.x * b.half.y * b.half.z; }

// A table: a top and four legs, 1 x 0.75 x 0.6 m, standing on y = 0.
Mesh tableMesh() {
  Mesh m = testmesh::box({-0.5f, 0.7f, -0.3f}, {0.5f, 0.75f, 0.3f});
  for (float x : {-0.45f, 0.4f})
    for (float z : {-0.25f, 0.2f}) m.append(testmesh::box({x, 0.f, z}, {x + 0.05f, 0.7f, z + 0.05f}));
  return m;
}

}  // namespace

TEST_CASE("physics: voxel boxes cover exactly the solid voxels, disjoint", "[physics]") {
  std::mt19937 rng(7);
  OccupancyGrid g(glm::ivec3(2, -1, 3), glm::ivec3(9, 7, 8), 0);
  std::size_t solid = 0;
  for (auto& v : g.data) solid += (v = rng() % 3 != 0);
  const Lattice lattice{0.1f, glm::vec3(0.f)};
  const auto boxes = mergeVoxelBoxes(g, lattice);
  double volume = 0;
  for (const auto& b : boxes) volume += boxVolume(b);
  CHECK(volume == Approx(solid * 1e-3).epsilon(1e-4));
  // Every voxel centre of the grid is in exactly as many boxes as it is solid (0 or 1).
  for (int z = 0; z < g.dims.z; ++z)
    for (int y = 0; y < g.dims.y; ++y)
      for (int x = 0; x < g.dims.x; ++x) {
        const glm::vec3 c = lattice.centre(g.lo + glm::ivec3(x, y, z));
        int inside = 0;
        for (const auto& b : boxes) inside += glm::all(glm::lessThan(glm::abs(c - b.centre), b.half));
        CHECK(inside == g.data[g.offset(x, y, z)]);
      }
}

TEST_CASE("physics: a compound keeps the mesh's bounds, the gap under a table and the cap", "[physics]") {
  const CollisionCompound cube = collisionCompound(testmesh::box({0.f, 0.f, 0.f}, {0.5f, 0.4f, 0.3f}), 0.02f, 48);
  REQUIRE(cube.boxes.size() == 1);
  CHECK(cube.boxes[0].centre.x == Approx(0.25f));
  CHECK(cube.boxes[0].half.y == Approx(0.2f));
  CHECK(cube.volume == Approx(0.5 * 0.4 * 0.3).epsilon(1e-4));

  const CollisionCompound table = collisionCompound(tableMesh(), 0.02f, 48);
  CHECK(table.boxes.size() <= 48);
  CHECK(table.pitch == Approx(0.02f));
  float bottom = 1.f;
  for (const auto& b : table.boxes) bottom = std::min(bottom, b.centre.y - b.half.y);
  CHECK(bottom == Approx(0.f).margin(1e-6));  // it stands where the mesh stands
  // Under the top, between the legs, is air: no box holds the point (0, 0.35, 0).
  for (const auto& b : table.boxes)
    CHECK_FALSE(glm::all(glm::lessThan(glm::abs(glm::vec3(0.f, 0.35f, 0.f) - b.centre), b.half)));
  // True volume 1 x 0.05 x 0.6 + 4 legs: within a voxel's half of every face.
  const double truth = 1.0 * 0.05 * 0.6 + 4 * 0.05 * 0.05 * 0.7;
  CHECK(table.volume == Approx(truth).epsilon(0.35));

  const CollisionCompound capped = collisionCompound(tableMesh(), 0.01f, 3);
  CHECK(capped.boxes.size() <= 3);
  CHECK(capped.pitch > 0.01f);
}

TEST_CASE("physics: the surface in a box is the triangles' part inside it", "[physics]") {
  Mesh m;
  m.vertices = {{-1.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 2.f, 0.f}};  // x from -1 to 1 at y = 0, apex at y = 2
  m.triangles = {{0, 1, 2}};
  m.triangle_material = {-1};
  const SurfaceInBox surface(m);
  // Cut at y = 1, the triangle is 1 wide (x in [-0.5, 0.5]); the box clips it further at x = 0.25.
  const Aabb in = surface.boundsInside({{-5.f, 1.f, -1.f}, {0.25f, 3.f, 1.f}});
  CHECK(in.lo.x == Approx(-0.5f));
  CHECK(in.hi.x == Approx(0.25f));
  CHECK(in.lo.y == Approx(1.f));
  CHECK(in.hi.y == Approx(2.f));
  CHECK(in.lo.z == Approx(0.f).margin(1e-6));
  CHECK(surface.boundsInside({{2.f, 0.f, -1.f}, {3.f, 1.f, 1.f}}).empty());                // beside it
  CHECK(surface.boundsInside({{-5.f, -1.f, 0.5f}, {5.f, 5.f, 1.f}}).empty());              // off its plane
  CHECK(surface.boundsInside({{-5.f, -1.f, -1.f}, {5.f, 5.f, 1.f}}).hi.y == Approx(2.f));  // whole
}

TEST_CASE("physics: a compound's outer faces lie on the model's surface, not a voxel beyond it", "[physics]") {
  // Legs 1.2 cm thick stand in 2 cm voxel columns: their boxes are 1.2 cm, where the legs are.
  Mesh table = testmesh::box({-0.5f, 0.7f, -0.3f}, {0.5f, 0.75f, 0.3f});
  for (float x : {-0.45f, 0.4f})
    for (float z : {-0.25f, 0.2f}) table.append(testmesh::box({x, 0.f, z}, {x + 0.012f, 0.7f, z + 0.012f}));
  const CollisionCompound c = collisionCompound(table, 0.02f, 48);
  int legs = 0;
  for (const CollisionBox& b : c.boxes) {
    const glm::vec3 lo = b.centre - b.half, hi = b.centre + b.half;
    if (lo.y > 0.01f) continue;  // not a leg's foot
    ++legs;
    const float x = lo.x < 0.f ? -0.45f : 0.4f, z = lo.z < 0.f ? -0.25f : 0.2f;
    CHECK(lo.x == Approx(x).margin(1e-4));
    CHECK(hi.x == Approx(x + 0.012f).margin(1e-4));
    CHECK(lo.z == Approx(z).margin(1e-4));
    CHECK(hi.z == Approx(z + 0.012f).margin(1e-4));
  }
  CHECK(legs == 4);
  // A shelf's shell: its board's top (0.305 m, off the lattice) is not the shell's top, and
  // what stands on it does not start inside it; the board is still there under it.
  Mesh shelf = testmesh::box({0.f, 0.285f, 0.f}, {0.5f, 0.305f, 0.3f});
  shelf.append(testmesh::box({0.f, 0.f, 0.3f}, {0.5f, 0.8f, 0.32f}));  // the back
  const CollisionCompound s = collisionCompound(shelf, 0.02f, 48, false);
  float board_top = 0.f;
  bool holds_board = false;
  for (const CollisionBox& b : s.boxes) {
    if (b.centre.z + b.half.z > 0.29f) continue;  // the back
    board_top = std::max(board_top, b.centre.y + b.half.y);
    holds_board = holds_board || glm::all(glm::lessThan(glm::abs(glm::vec3(0.2f, 0.303f, 0.15f) - b.centre), b.half));
    if (b.centre.y + b.half.y > 0.3049f) CHECK(2.f * b.half.y >= Approx(0.02f));  // a voxel thick: static, not a film
  }
  CHECK(board_top == Approx(0.305f).margin(1e-5));
  CHECK(holds_board);
  // Nor does it meet a ledge of air: the band's voxels beyond the surface, with no surface
  // in them (a board's top at 0.318 m, its front edge at 0.29 m, both off the lattice).
  Mesh ledge = testmesh::box({0.f, 0.298f, 0.f}, {0.5f, 0.318f, 0.29f});
  ledge.append(testmesh::box({0.f, 0.f, 0.3f}, {0.5f, 0.8f, 0.32f}));
  for (const CollisionBox& b : collisionCompound(ledge, 0.02f, 48, false).boxes)
    if (b.centre.z + b.half.z < 0.295f) CHECK(b.centre.y - b.half.y < 0.318f);
}

TEST_CASE("physics: walls stand outside the floor, and move out of what pokes into them", "[physics]") {
  const Polygon2 floor = {{0.f, 0.f}, {4.f, 0.f}, {4.f, 3.f}, {0.f, 3.f}};
  for (const Polygon2& f : {floor, Polygon2(floor.rbegin(), floor.rend())}) {
    auto walls = wallBoxes(f, 2.5f, 0.1f);
    REQUIRE(walls.size() == 4);
    for (const auto& w : walls) {
      CHECK_FALSE(pointInPolygon(f, glm::vec2(w.box.centre.x, w.box.centre.z)));
      CHECK(w.box.half.y == Approx(1.25f));
      CHECK(w.box.centre.y == Approx(1.25f));
    }
    PhysicsBody bed;
    bed.position = glm::vec3(3.9f, 0.3f, 1.5f);  // 3 cm into the wall at x = 4
    bed.compound.boxes = {{glm::vec3(0.f), glm::vec3(0.13f, 0.3f, 0.5f)}};
    CHECK(clearWalls(walls, {bed}, f) == Approx(0.031f).margin(1e-4));
    for (const auto& w : walls)
      if (w.outward.x > 0.5f) CHECK(w.box.centre.x - w.box.half.z == Approx(4.031f).margin(1e-4));
  }
}

TEST_CASE("physics: settings refuse unknown keys and absurd values by key", "[physics]") {
  const PhysicsSettings shipped = loadPhysicsSettings();
  CHECK(shipped.fixed.count("pendant_lamp"));
  CHECK(shipped.densityOf("double_bed") < shipped.densityOf("chair"));
  CHECK(shipped.densityOf("no_such_class") == shipped.default_density);
  CHECK_THROWS_WITH(physicsSettingsFromJson(Json{{"density", {{"default", 1e6}}}}, "p.json"),
                    Catch::Contains("p.json.density.default"));
  CHECK_THROWS_WITH(physicsSettingsFromJson(Json{{"density", {{"chair", -1}}}}, "p.json"),
                    Catch::Contains("p.json.density.chair"));
  CHECK_THROWS_WITH(physicsSettingsFromJson(Json{{"seconds", 1e9}}, "p.json"), Catch::Contains("p.json.seconds"));
  CHECK_THROWS_WITH(physicsSettingsFromJson(Json{{"gravity", 1}}, "p.json"), Catch::Contains("p.json.gravity: unknown"));
  CHECK_THROWS_AS(physicsSettingsFromJson(Json{{"pitch", {{"room", 0}}}}, "p.json"), ConfigError);
}

TEST_CASE("physics: what a motion means", "[physics]") {
  const PhysicsSettings s;
  ObjectMotion m;
  m.end = m.start = glm::vec3(1.f, 0.5f, 1.f);
  CHECK(judgeMotion(m, s) == "stable");
  m.fixed = true;
  CHECK(judgeMotion(m, s) == "fixed");
  m.fixed = false;
  auto moved = [&](glm::vec3 d, double tilt = 0, double speed = 0) {
    ObjectMotion x = m;
    x.end = m.start + d;
    x.move = glm::length(d);
    x.tilt_deg = x.turn_deg = tilt;
    x.peak_horizontal_speed = speed;
    return judgeMotion(x, s);
  };
  CHECK(moved({0.f, -0.1f, 0.f}) == "dropped");
  CHECK(moved({0.f, 0.05f, 0.f}) == "lifted");
  CHECK(moved({0.05f, 0.f, 0.f}) == "slid");
  CHECK(moved({0.5f, 0.f, 0.f}) == "thrown");
  CHECK(moved({0.05f, 0.f, 0.f}, 0, 3.0) == "thrown");
  CHECK(moved({0.1f, -0.1f, 0.f}, 80) == "fell_over");
  CHECK(moved({0.f, 0.f, 0.f}, 10) == "turned");
}

namespace {

// A 4 x 4 m room: a cube on the floor, a cube 10 cm above it, a lamp at the ceiling (a
// fixed class), a table; with a manifest, as generate leaves a folder.
fs::path writeRoom(const fs::path& root, const std::string& id) {
  const fs::path dir = root / id;
  fs::create_directories(dir);
  writeObj(dir / "cube.obj", testmesh::box({-0.25f, 0.f, -0.25f}, {0.25f, 0.5f, 0.25f}));
  writeObj(dir / "table.obj", tableMesh());
  writeObj(root / "lamp.obj", testmesh::box({-0.25f, 0.f, -0.25f}, {0.25f, 0.5f, 0.25f}));  // outside the folder
  ResultScene s;
  s.scene_id = id;
  s.room_type = "bedroom";
  s.height = 2.6f;
  s.floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
  const struct {
    const char* category;
    const char* mesh;
    glm::vec3 at;
  } objects[] = {{"nightstand", "cube.obj", {1.f, 0.f, 1.f}},
                 {"cabinet", "cube.obj", {-1.f, 0.1f, -1.f}},
                 {"ceiling_lamp", "../lamp.obj", {0.f, 2.1f, 0.f}},
                 {"table", "table.obj", {1.f, 0.f, -1.f}}};
  int i = 0;
  for (const auto& spec : objects) {
    ResultObject o;
    o.index = i++;
    o.category = spec.category;
    o.anchor.position = spec.at;
    o.anchor.size = glm::vec3(0.25f);
    o.asset = ResultAsset{spec.mesh, spec.mesh, 1.f};
    glm::mat4 m(1.f);
    m[3] = glm::vec4(spec.at, 1.f);
    o.matrix = m;
    s.objects.push_back(o);
  }
  writeResultObjects(dir / "objects.json", s);
  writeResultManifest(dir, {kStageGenerated, kStageRendered, kStageRetrieved});
  return dir;
}

}  // namespace

TEST_CASE("simulate: a room settles in MuJoCo, and what stands, drops and hangs is told apart", "[physics][cli]") {
  if (!engineOrSkip()) return;
  ScratchDir tmp("physics_room");
  const fs::path dir = writeRoom(tmp.path / "results", "room");
  const CliResult r = runVoxscene("--threads 1 simulate " + (tmp.path / "results").string() + " --out " +
                                  (tmp.path / "physics_summary.json").string() + " --write-settled " +
                                  (tmp.path / "settled").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  const Json physics = readJsonFile(dir / "physics.json");
  CHECK(physics.at("format") == "voxscene-physics");
  CHECK_THAT(physics.at("engine").get<std::string>(), Catch::StartsWith("MuJoCo"));
  const Json& o = physics.at("objects");
  REQUIRE(o.size() == 4);
  CHECK(o[0].at("verdict") == "stable");
  CHECK(o[1].at("verdict") == "dropped");
  CHECK(o[1].at("translation")[1].get<double>() == Approx(-0.1).margin(0.01));
  CHECK(o[2].at("verdict") == "fixed");
  CHECK(o[3].at("verdict") == "stable");
  CHECK(o[3].at("mass").get<double>() > 0.0);
  const Json summary = physics.at("summary");
  CHECK(summary.at("free_objects") == 3);
  CHECK(summary.at("stable_share").get<double>() == Approx(2.0 / 3.0).epsilon(1e-3));
  CHECK(summary.at("floating_share").get<double>() == Approx(1.0 / 3.0).epsilon(1e-3));
  CHECK(summary.at("simulated_s").get<double>() == Approx(2.0));
  // scene.xml: what MuJoCo loaded, free joints but on the lamp, the room's walls.
  const std::string xml = readFileBytes(dir / "scene.xml");
  CHECK_THAT(xml, Catch::Contains("<freejoint name=\"object_0\"/>") && Catch::Contains("<freejoint name=\"object_3\"/>") &&
                      !Catch::Contains("<freejoint name=\"object_2\"/>") && Catch::Contains("name=\"wall_3\"") &&
                      Catch::Contains("type=\"mesh\""));
  // The folder is complete with its new stage; the summary lists the scene.
  const ManifestCheck m = verifyResultManifest(dir);
  CHECK(m.ok);
  CHECK(m.stages.back() == kStagePhysics);
  CHECK(readJsonFile(tmp.path / "physics_summary.json").at("scenes").size() == 1);
  // The settled copy: the dropped cube 10 cm lower, the others where they were.
  const ResultScene settled = readResultObjects(tmp.path / "settled" / "room" / "objects.json");
  CHECK((*settled.objects[1].matrix)[3].y == Approx(0.0f).margin(0.01f));
  CHECK((*settled.objects[0].matrix)[3].x == Approx(1.0f).margin(0.005f));
  CHECK(verifyResultManifest(tmp.path / "settled" / "room").ok);
  CHECK(fs::is_regular_file(tmp.path / "settled" / "room" / "scene.glb"));
  CHECK(fs::is_regular_file(tmp.path / "settled" / "room" / "persp.png"));
  CHECK(readJsonFile(tmp.path / "settled" / "room" / "objects.json").at("provenance").contains("simulate"));
  // Every asset path still leads to its mesh from the copy, the fixed lamp's included.
  for (const ResultObject& o : settled.objects)
    CHECK(fs::is_regular_file(resolveResultPath(tmp.path / "settled" / "room" / "objects.json", o.asset->path)));
}

TEST_CASE("simulate: scenes simulated at once come out as one at a time, in the same order", "[physics][cli]") {
  if (!engineOrSkip()) return;
  ScratchDir tmp("physics_jobs");
  for (const char* run : {"one", "three"})
    for (const char* id : {"room_a", "room_b", "room_c"}) writeRoom(tmp.path / run, id);
  for (const auto& [run, jobs] : {std::pair<std::string, int>{"one", 1}, {"three", 3}}) {
    const CliResult r = runVoxscene("--threads 1 simulate " + (tmp.path / run).string() + " --jobs " +
                                    std::to_string(jobs) + " --out " + (tmp.path / (run + ".json")).string());
    INFO(r.output);
    REQUIRE(r.code == 0);
  }
  const Json one = readJsonFile(tmp.path / "one.json"), three = readJsonFile(tmp.path / "three.json");
  CHECK(three.at("summary").at("jobs") == 3);
  REQUIRE(three.at("scenes").size() == 3);
  for (int i = 0; i < 3; ++i) {
    const std::string id = one.at("scenes")[i].at("scene_id");
    CHECK(three.at("scenes")[i].at("scene_id") == id);
    // Every object's motion and verdict to the bit (MuJoCo is deterministic per scene).
    CHECK(readJsonFile(tmp.path / "one" / id / "physics.json").at("objects") ==
          readJsonFile(tmp.path / "three" / id / "physics.json").at("objects"));
  }
  CHECK(one.at("summary").at("stable_share") == three.at("summary").at("stable_share"));
}

TEST_CASE("simulate: the example bedroom, generated and furnished, loads and steps in MuJoCo", "[physics][cli]") {
  if (!engineOrSkip()) return;
  ScratchDir tmp("physics_example");
  const std::string env = "VOXSCENE_CAD=" + (fs::path(VOXSCENE_TEST_DATA) / "front_tiny" / "future").string() + " ";
  const CliResult gen = runCommand(env + VOXSCENE_BINARY + " --threads 1 generate --steps 2 --no-views --anchors " +
                                   std::string(VOXSCENE_SOURCE_DIR) + "/data/examples/bedroom.json --out " +
                                   (tmp.path / "out").string());
  INFO(gen.output);
  REQUIRE(gen.code == 0);
  const CliResult sim = runVoxscene("--threads 1 simulate " + (tmp.path / "out").string());
  INFO(sim.output);
  REQUIRE(sim.code == 0);
  const fs::path dir = tmp.path / "out" / "synth-bedroom-s1-00741_Bedroom-741";
  const Json physics = readJsonFile(dir / "physics.json");
  CHECK(physics.at("summary").at("simulated_s").get<double>() == Approx(2.0));
  CHECK(physics.at("summary").at("free_objects").get<int>() >= 2);
  CHECK(physics.at("summary").at("engine_warnings") == 0);
  CHECK(readFileBytes(dir / "scene.xml").find("<freejoint") != std::string::npos);
}

TEST_CASE("simulate: a missing mesh, an absurd density, 10 000 objects: one line and exit 1", "[physics][cli]") {
  ScratchDir tmp("physics_bad");
  const fs::path dir = writeRoom(tmp.path, "room");
  auto errorLines = [](const CliResult& r) {
    int n = 0;
    for (std::size_t at = 0; (at = r.output.find("[error]", at)) != std::string::npos; ++at) ++n;
    return n;
  };
  if (physicsEngineAvailable()) {
    fs::remove(dir / "table.obj");
    const CliResult missing = runVoxscene("--threads 1 simulate " + dir.string());
    INFO(missing.output);
    CHECK(missing.code == 1);
    CHECK_THAT(missing.output, Catch::Contains((dir / "table.obj").string()) && Catch::Contains("not found"));
    CHECK(errorLines(missing) == 1);
    CHECK_FALSE(fs::exists(dir / "physics.json"));
  }
  std::ofstream(tmp.path / "dense.json") << R"({"density": {"default": 1e7}})";
  const CliResult dense = runVoxscene("simulate " + dir.string() + " --physics " + (tmp.path / "dense.json").string());
  INFO(dense.output);
  CHECK(dense.code == 1);
  CHECK_THAT(dense.output, Catch::Contains("density.default"));
  CHECK(errorLines(dense) == 1);

  if (!physicsEngineAvailable()) return;
  ResultScene crowd = readResultObjects(dir / "objects.json");
  crowd.scene_id = "crowd";
  const ResultObject one = crowd.objects[0];
  crowd.objects.clear();
  for (int i = 0; i < 10000; ++i) {
    ResultObject o = one;
    o.index = i;
    crowd.objects.push_back(o);
  }
  fs::create_directories(tmp.path / "crowd");
  fs::copy_file(dir / "cube.obj", tmp.path / "crowd" / "cube.obj");
  writeResultObjects(tmp.path / "crowd" / "objects.json", crowd);
  const CliResult many = runVoxscene("simulate " + (tmp.path / "crowd").string());
  INFO(many.output);
  CHECK(many.code == 1);
  CHECK_THAT(many.output, Catch::Contains("10000 objects") && Catch::Contains("--max-objects"));
  CHECK(errorLines(many) == 1);
}

namespace {

// Two staircases meeting along a diagonal, 5–6 cm apart: three steps of about 21 cm
// along x, one object's depth along z growing by 30 cm a step, the other starting after
// it ends. Every face lies in the middle of a voxel (of each mesh's lattice, whose origin
// is its lowest corner), so that the voxels keep it. Each is three boxes; at a cap of two
// it is merged coarser, and a box spanning two steps reaches 30 cm past the shallower
// one, into the other staircase.
Mesh staircase(bool front) {
  const float x[] = {0.f, 0.21f, 0.43f, 0.65f}, depth[] = {0.31f, 0.61f, 0.91f}, gap[] = {0.05f, 0.06f, 0.06f};
  Mesh m;
  for (int i = 0; i < 3; ++i)
    m.append(front ? testmesh::box({x[i], 0.f, 0.f}, {x[i + 1], 0.3f, depth[i]})
                   : testmesh::box({x[i], 0.f, depth[i] + gap[i]}, {x[i + 1], 0.3f, 1.5f}));
  return m;
}

fs::path writeStaircases(const fs::path& root, bool both) {
  const fs::path dir = root / (both ? "both" : "alone");
  fs::create_directories(dir);
  writeObj(dir / "front.obj", staircase(true));
  writeObj(dir / "back.obj", staircase(false));
  ResultScene s;
  s.scene_id = dir.filename().string();
  s.room_type = "bedroom";
  s.floor = {{-1.f, -1.f}, {2.f, -1.f}, {2.f, 2.f}, {-1.f, 2.f}};
  for (int i = 0; i < (both ? 2 : 1); ++i) {
    ResultObject o;
    o.index = i;
    o.category = "cabinet";
    o.anchor.size = glm::vec3(0.5f);
    const std::string mesh = i == 0 ? "front.obj" : "back.obj";
    o.asset = ResultAsset{mesh, mesh, 1.f};
    o.matrix = glm::mat4(1.f);
    s.objects.push_back(o);
  }
  writeResultObjects(dir / "objects.json", s);
  return dir;
}

}  // namespace

TEST_CASE("physics: a compound merged coarse where it reaches into a neighbour's is merged again finer",
          "[physics]") {
  PhysicsSettings settings;
  settings.max_boxes = 2;
  settings.max_boxes_touching = 8;
  // The volume where two compounds overlap (each one's boxes are disjoint, so the pairs'
  // overlaps add up to it).
  auto shared = [](const CollisionCompound& a, glm::vec3 at_a, const CollisionCompound& b, glm::vec3 at_b) {
    double v = 0;
    for (const CollisionBox& f : a.boxes)
      for (const CollisionBox& k : b.boxes) {
        const glm::vec3 lo = glm::max(at_a + f.centre - f.half, at_b + k.centre - k.half);
        const glm::vec3 hi = glm::min(at_a + f.centre + f.half, at_b + k.centre + k.half);
        if (glm::all(glm::greaterThan(hi, lo))) v += double(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
      }
    return v;
  };
  // The premise: at the cap both are coarse and reach into each other.
  const CollisionCompound front = collisionCompound(staircase(true), settings.room_pitch, settings.max_boxes);
  const CollisionCompound back = collisionCompound(staircase(false), settings.room_pitch, settings.max_boxes);
  REQUIRE(front.pitch > settings.room_pitch);
  REQUIRE(shared(front, glm::vec3(0.f), back, glm::vec3(0.f)) > 0.005);

  const ScratchDir scratch("physics_touching");
  const PhysicsScene alone = buildPhysicsScene(writeStaircases(scratch.path, false), settings);
  REQUIRE(alone.bodies.size() == 1);
  CHECK(alone.bodies[0].compound.pitch == Approx(front.pitch));  // nothing near: as merged

  const PhysicsScene both = buildPhysicsScene(writeStaircases(scratch.path, true), settings);
  REQUIRE(both.bodies.size() == 2);
  for (const PhysicsBody& b : both.bodies) {
    CHECK(b.compound.pitch == Approx(settings.room_pitch));
    CHECK(b.compound.boxes.size() == 3);
    CHECK(b.mass == Approx(b.compound.volume * settings.densityOf("cabinet")));
  }
  CHECK(shared(both.bodies[0].compound, both.bodies[0].position, both.bodies[1].compound, both.bodies[1].position) ==
        Approx(0.0).margin(1e-6));
}

TEST_CASE("physics: scene.xml preallocates contacts for the moving boxes, never past what MuJoCo can hold",
          "[physics]") {
  PhysicsScene scene;
  scene.scene_id = "many_boxes";
  PhysicsBody body;
  body.category = "cabinet";
  body.compound.boxes.assign(40, CollisionBox{glm::vec3(0.f), glm::vec3(0.01f)});
  scene.bodies.push_back(body);
  scene.statics.assign(1000, StaticBox{"structure_0", {glm::vec3(0.f), glm::vec3(0.1f)}, 0.f, glm::vec2(0.f)});
  const PhysicsSettings settings;
  // Two a moving box and a hundred more; the thousand static boxes add none.
  CHECK_THAT(mjcfText(scene, settings, {fs::path()}), Catch::Contains("nconmax=\"180\" njmax=\"720\""));
  scene.bodies[0].compound.boxes.resize(5000);
  CHECK_THAT(mjcfText(scene, settings, {fs::path()}),
             Catch::Contains("nconmax=\"" + std::to_string(kMaxMujocoContacts) + "\""));
}
