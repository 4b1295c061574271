// The 3D-FRONT / 3D-FUTURE readers and the ATISS class tables on a hand-written house
// (tests/data/front_tiny): every expected value below is worked out by hand.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/front_reader.h"
#include "voxscene/io/future_db.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const fs::path kTiny = fs::path(VOXSCENE_TEST_DATA) / "front_tiny";

// The rooms of type `opt.room_type` in the tiny house, read with that type's class table.
std::vector<RoomScene> readTinyHouse(const FutureDatabase& db, const FrontReadOptions& opt,
                                     FrontReadReport* report = nullptr) {
  return readFrontHouse(kTiny / "house.json", db, ClassTable::load(opt.room_type), opt, report);
}

// Writes `text` to dir/name (parents made) and returns that path.
fs::path writeIn(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// Polygon equality up to the starting vertex (same orientation).
bool sameRing(const Polygon2& got, const Polygon2& want, float tol = 1e-5f) {
  if (got.size() != want.size()) return false;
  for (std::size_t s = 0; s < got.size(); ++s) {
    bool ok = true;
    for (std::size_t i = 0; i < want.size() && ok; ++i)
      ok = glm::length(got[(s + i) % got.size()] - want[i]) <= tol;
    if (ok) return true;
  }
  return false;
}

template <class E, class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  FAIL("expected an exception");
  return {};
}

const SceneObject* objectOf(const RoomScene& s, const std::string& cls) {
  for (const auto& o : s.objects)
    if (o.category == cls) return &o;
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------
// Class tables

TEST_CASE("class tables hold the ATISS vocabularies", "[front]") {
  const ClassTable bed = ClassTable::load("bedroom");
  CHECK(bed.roomType() == "bedroom");
  CHECK(bed.classes().size() == 21);
  CHECK(bed.classes().front() == "armchair");
  CHECK(bed.indexOf("double_bed") == 8);
  CHECK(bed.indexOf("wardrobe") == 20);
  CHECK(bed.indexOf("lounge_chair") == -1);

  const ClassTable living = ClassTable::load("livingroom");
  CHECK(living.classes().size() == 24);
  for (const char* rt : {"diningroom", "library"}) {
    const ClassTable t = ClassTable::load(rt);
    CHECK(t.roomType() == rt);
    CHECK(t.classes() == living.classes());
    CHECK(t.classOf("Wine Cabinet") == std::optional<std::string>("wine_cabinet"));
  }

  const ClassTable shelf = ClassTable::load("shelf");
  CHECK(shelf.classes().size() == 16);
  CHECK(shelf.classes().front() == "largeshelf");
  CHECK(shelf.classes().back() == "wineglass");
  CHECK(shelf.classOf("Wine Glass") == std::optional<std::string>("wineglass"));
  CHECK(shelf.classOf("vase") == std::optional<std::string>("jar"));
}

TEST_CASE("class lookup normalises case and ' / '", "[front]") {
  const ClassTable bed = ClassTable::load("bedroom");
  const ClassTable living = ClassTable::load("livingroom");
  const std::string lounge = "Lounge Chair / Cafe Chair / Office Chair";
  CHECK(bed.classOf(lounge) == std::optional<std::string>("chair"));
  CHECK(living.classOf(lounge) == std::optional<std::string>("lounge_chair"));
  CHECK(bed.classOf("King-size Bed") == std::optional<std::string>("double_bed"));
  CHECK(bed.classOf("  KING-SIZE BED ") == std::optional<std::string>("double_bed"));
  CHECK(bed.classOf("Corner/Side Table") == std::optional<std::string>("table"));
  CHECK(living.classOf("Corner/Side Table") == std::optional<std::string>("corner_side_table"));
  CHECK(living.classOf("Children Cabinet") == std::optional<std::string>("cabinet"));
  CHECK_FALSE(bed.classOf("Floor Lamp"));
  CHECK_FALSE(living.classOf("King-size Bed"));
  CHECK(normaliseCategory("Three-Seat / Multi-seat Sofa") == "three-seat/multi-seat sofa");
}

TEST_CASE("class table files are checked key by key", "[front]") {
  ScratchDir dir("front_class_files");
  const std::string good_head = R"({"room_type": "toy", "classes": ["a", "b"], )";
  const fs::path ok = writeIn(dir.path, "ok.json", good_head + R"("categories": {"Thing / Other": "b"}})");
  const ClassTable t = ClassTable::fromFile(ok);
  CHECK(t.classOf("thing/other") == std::optional<std::string>("b"));
  CHECK(t.indexOf("b") == 1);

  const fs::path extra = writeIn(dir.path, "extra.json", good_head + R"("categories": {}, "colour": 3})");
  std::string msg = messageOf<ConfigError>([&] { ClassTable::fromFile(extra); });
  CHECK_THAT(msg, Catch::Contains("extra.json") && Catch::Contains("colour"));

  const fs::path bad_cls = writeIn(dir.path, "badcls.json", good_head + R"("categories": {"sofa": "c"}})");
  msg = messageOf<ConfigError>([&] { ClassTable::fromFile(bad_cls); });
  CHECK_THAT(msg, Catch::Contains("badcls.json") && Catch::Contains("sofa") && Catch::Contains("'c'"));

  const fs::path dup = writeIn(dir.path, "dup.json", R"({"room_type": "t", "classes": ["a", "a"], "categories": {}})");
  CHECK_THROWS_AS(ClassTable::fromFile(dup), ConfigError);
  const fs::path missing = writeIn(dir.path, "missing.json", R"({"room_type": "t", "classes": ["a"]})");
  CHECK_THROWS_AS(ClassTable::fromFile(missing), ConfigError);
  CHECK_THROWS_AS(ClassTable::fromFile(dir.path / "absent.json"), IoError);
  CHECK_THROWS_AS(ClassTable::fromFile(writeIn(dir.path, "syntax.json", "{\"room_type\": ")), FormatError);

  msg = messageOf<ConfigError>([] { ClassTable::load("kitchen"); });
  CHECK_THAT(msg, Catch::Contains("kitchen"));
  CHECK_THROWS_AS(ClassTable::load("../classes/bedroom"), ConfigError);
  CHECK_THROWS_AS(ClassTable::load(""), ConfigError);
}

TEST_CASE("VOXSCENE_CONFIGS moves the configs folder", "[front]") {
  ScratchDir dir("front_configs_env");
  writeIn(dir.path, "classes/toy.json", R"({"room_type": "toy", "classes": ["a"], "categories": {"x": "a"}})");
  const char* before = std::getenv("VOXSCENE_CONFIGS");
  const std::string saved = before ? before : "";
  ::setenv("VOXSCENE_CONFIGS", dir.path.c_str(), 1);
  CHECK(configsDir() == dir.path);
  CHECK(ClassTable::load("toy").classOf("X") == std::optional<std::string>("a"));
  CHECK_THROWS_AS(ClassTable::load("bedroom"), ConfigError);
  if (before) ::setenv("VOXSCENE_CONFIGS", saved.c_str(), 1);
  else ::unsetenv("VOXSCENE_CONFIGS");
  CHECK(fs::exists(configsDir() / "classes" / "bedroom.json"));
}

TEST_CASE("room types are selected by substring", "[front]") {
  CHECK(roomTypeMatches("MasterBedroom", "bedroom"));
  CHECK(roomTypeMatches("KidsRoom-with-Bed", "bedroom"));
  CHECK(roomTypeMatches("LivingDiningRoom", "livingroom"));
  CHECK(roomTypeMatches("LivingDiningRoom", "diningroom"));
  CHECK(roomTypeMatches("Library", "library"));
  CHECK_FALSE(roomTypeMatches("LivingRoom", "bedroom"));
  CHECK_FALSE(roomTypeMatches("LivingRoom", "diningroom"));
  CHECK_FALSE(roomTypeMatches("Kitchen", "livingroom"));
  CHECK_FALSE(roomTypeMatches("Bedroom", "shelf"));
}

// ---------------------------------------------------------------------------------
// 3D-FUTURE database

TEST_CASE("the 3D-FUTURE database reads model_info and meshes", "[front]") {
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  REQUIRE(db.models().size() == 5);
  const FutureModel* bed = db.find("bed-0001");
  REQUIRE(bed);
  CHECK(bed->category == "King-size Bed");
  CHECK(bed->super_category == "Bed");
  CHECK(bed->theme.empty());  // null
  CHECK(bed->obj_path == kTiny / "future" / "bed-0001" / "raw_model.obj");
  CHECK(db.find("ghost-9999") == nullptr);

  // Six quads -> twelve triangles, with the MTL colour.
  const auto mesh = db.loadMesh("bed-0001");
  REQUIRE(mesh);
  CHECK(mesh->vertices.size() == 8);
  CHECK(mesh->triangles.size() == 12);
  REQUIRE(mesh->materials.size() == 1);
  CHECK(mesh->materials[0].diffuse.r == Approx(0.6f));
  CHECK(mesh->surfaceArea() == Approx(2 * (1.6 * 0.6 + 1.6 * 2.2 + 0.6 * 2.2)));
  CHECK(db.loadMesh("bed-0001") == mesh);  // cached
  const Aabb b = db.modelBounds("nightstand-0002");
  CHECK(b.lo.x == Approx(-0.25f));
  CHECK(b.hi.y == Approx(0.5f));

  const std::string msg = messageOf<IoError>([&] { db.loadMesh("stool-0005"); });
  CHECK_THAT(msg, Catch::Contains("stool-0005") && Catch::Contains("raw_model.obj"));
  CHECK_THROWS_AS(db.loadMesh("ghost-9999"), IoError);
  CHECK_THROWS_AS(FutureDatabase::open(kTiny / "nowhere"), IoError);
}

TEST_CASE("meshes load once across threads", "[front]") {
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  const std::vector<std::string> ids = {"bed-0001", "nightstand-0002", "chair-0003"};
  std::vector<std::vector<std::shared_ptr<const Mesh>>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 3; ++k) got[t].push_back(db.loadMesh(ids[(t + k) % 3]));
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) CHECK(got[t][k] == db.loadMesh(ids[(t + k) % 3]));
}

TEST_CASE("malformed model_info.json names the entry", "[front]") {
  ScratchDir dir("front_model_info");
  writeIn(dir.path, "model_info.json", R"([{"model_id": "a", "category": null}, 3])");
  std::string msg = messageOf<FormatError>([&] { FutureDatabase::open(dir.path); });
  CHECK_THAT(msg, Catch::Contains("model_info.json") && Catch::Contains("[1]"));

  writeIn(dir.path, "model_info.json", R"([{"model_id": "a"}, {"model_id": "b", "category": 5}])");
  msg = messageOf<FormatError>([&] { FutureDatabase::open(dir.path); });
  CHECK_THAT(msg, Catch::Contains("[1].category"));

  writeIn(dir.path, "model_info.json", R"([{"model_id": "../escape"}])");
  CHECK_THROWS_AS(FutureDatabase::open(dir.path), FormatError);
  writeIn(dir.path, "model_info.json", R"({"model_id": "a"})");
  CHECK_THROWS_AS(FutureDatabase::open(dir.path), FormatError);
  writeIn(dir.path, "model_info.json", "[\n{\"model_id\": \"a\"},\n{\"model_id\" \"b\"}\n]");
  msg = messageOf<FormatError>([&] { FutureDatabase::open(dir.path); });
  CHECK_THAT(msg, Catch::Contains("model_info.json") && Catch::Contains("line 3"));
}

// ---------------------------------------------------------------------------------
// 3D-FRONT houses

TEST_CASE("a bedroom is read into the room frame", "[front]") {
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  FrontReadReport report;
  const auto rooms = readTinyHouse(db, FrontReadOptions{"bedroom"}, &report);
  REQUIRE(rooms.size() == 1);
  const RoomScene& s = rooms[0];
  CHECK(s.scene_id == "house-tiny_MasterBedroom-101");
  CHECK(s.raw_type == "MasterBedroom");
  CHECK(s.room_type == "bedroom");
  CHECK(s.height == Approx(2.6f));  // the Ceiling mesh

  // Floor x in [1, 5], z in [2, 5] (house frame): centroid (3, 0, 3.5).
  CHECK(s.floor_centroid.x == Approx(3.f));
  CHECK(s.floor_centroid.y == 0.f);
  CHECK(s.floor_centroid.z == Approx(3.5f));
  CHECK(sameRing(s.floor, {{-2.f, -1.5f}, {2.f, -1.5f}, {2.f, 1.5f}, {-2.f, 1.5f}}));
  CHECK(signedArea(s.floor) == Approx(12.0));

  REQUIRE(s.objects.size() == 2);
  const SceneObject* bed = objectOf(s, "double_bed");
  REQUIRE(bed);
  CHECK(bed->model_id == "bed-0001");
  CHECK(bed->instance_id == "furniture/0");
  CHECK(fs::path(bed->mesh_path) == kTiny / "future" / "bed-0001" / "raw_model.obj");
  REQUIRE(bed->mesh);
  // Raw bbox centre (0, 0.3, 0.1) -> scaled (0, 0.3, 0.09) -> yaw 90° (x' = z, z' = -x)
  // (0.09, 0.3, 0) -> + pos - centroid = (2-3, 0, 4-3.5).
  CHECK(bed->box.position.x == Approx(-0.91f).margin(1e-5));
  CHECK(bed->box.position.y == Approx(0.3f).margin(1e-5));
  CHECK(bed->box.position.z == Approx(0.5f).margin(1e-5));
  // Half extents (0.8, 0.3, 1.1) * scale (1.1, 1, 0.9).
  CHECK(bed->box.size.x == Approx(0.88f));
  CHECK(bed->box.size.y == Approx(0.3f));
  CHECK(bed->box.size.z == Approx(0.99f));
  CHECK(bed->box.angle == Approx(M_PI / 2).margin(1e-5));
  CHECK(bed->box.category == "double_bed");
  // The raw corner (0.8, 0.6, 1.2) -> (0.88, 0.6, 1.08) -> (1.08, 0.6, -0.88) -> room frame.
  const glm::vec4 v = bed->transform * glm::vec4(0.8f, 0.6f, 1.2f, 1.f);
  CHECK(v.x == Approx(0.08f).margin(1e-5));
  CHECK(v.y == Approx(0.6f).margin(1e-5));
  CHECK(v.z == Approx(-0.38f).margin(1e-5));
  CHECK(v.w == Approx(1.f));
  // The box holds every vertex of the placed mesh.
  for (const auto& p : bed->worldMesh().vertices) CHECK(bed->box.contains(p, 1e-4f));

  const SceneObject* ns = objectOf(s, "nightstand");
  REQUIRE(ns);
  CHECK(ns->box.position.x == Approx(1.5f));
  CHECK(ns->box.position.y == Approx(0.25f));
  CHECK(ns->box.position.z == Approx(1.1f));
  CHECK(ns->box.angle == Approx(0.f).margin(1e-6));

  // valid:false, a jid not in the db, a Floor Lamp, a stool whose OBJ is missing.
  CHECK(report.houses == 1);
  CHECK(report.rooms_seen == 3);
  CHECK(report.count(FrontSkipReason::kInvalid) == 1);
  CHECK(report.count(FrontSkipReason::kMissingJid) == 1);
  CHECK(report.count(FrontSkipReason::kUnknownCategory) == 1);
  CHECK(report.count(FrontSkipReason::kMeshUnreadable) == 1);
  CHECK(report.count(FrontSkipReason::kUnresolvedRef) == 0);
  REQUIRE(report.rooms.size() == 1);
  CHECK(report.rooms[0].objects == 2);
  CHECK(report.rooms[0].skipped == 4);
  const auto ghost = std::find_if(report.skipped.begin(), report.skipped.end(), [](const FrontSkip& k) {
    return k.reason == FrontSkipReason::kMissingJid;
  });
  CHECK(ghost->jid == "ghost-9999");
  CHECK(ghost->where == "scene.room[0].children[5]");
  CHECK_THAT(report.toString(), Catch::Contains("missing_jid 1") &&
                                    Catch::Contains("house-tiny_MasterBedroom-101"));
}

TEST_CASE("living and dining rooms are selected by type", "[front]") {
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  FrontReadReport report;
  const auto living = readTinyHouse(db, FrontReadOptions{"livingroom"}, &report);
  REQUIRE(living.size() == 1);
  const RoomScene& s = living[0];
  CHECK(s.scene_id == "house-tiny_LivingRoom-202");
  CHECK(s.height == Approx(3.f));  // the WallInner mesh
  // Two floor meshes, one with a clockwise triangle, meeting at a T-junction (12, 2):
  // an L of area 12 around the centroid (12, 0, 2).
  CHECK(s.floor_centroid.x == Approx(12.f));
  CHECK(s.floor_centroid.z == Approx(2.f));
  CHECK(sameRing(s.floor, {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 0.f}, {0.f, 0.f}, {0.f, 2.f}, {-2.f, 2.f}}));
  REQUIRE(s.objects.size() == 1);
  CHECK(s.objects[0].category == "lounge_chair");
  CHECK(s.objects[0].box.angle == Approx(-M_PI / 2).margin(1e-5));
  CHECK(s.objects[0].box.position.x == Approx(-1.f));
  CHECK(s.objects[0].box.position.z == Approx(-1.f));
  CHECK(report.count(FrontSkipReason::kUnknownCategory) == 1);  // the nightstand

  const FrontReadOptions dining{"diningroom"};
  CHECK(readTinyHouse(db, dining).empty());
  const FrontReadOptions library{"library"};
  CHECK(readTinyHouse(db, library).empty());
}

TEST_CASE("without meshes the boxes are the same", "[front]") {
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  FrontReadOptions opt{"bedroom"};
  opt.load_meshes = false;
  const auto rooms = readTinyHouse(db, opt);
  REQUIRE(rooms.size() == 1);
  const SceneObject* bed = objectOf(rooms[0], "double_bed");
  REQUIRE(bed);
  CHECK_FALSE(bed->mesh);
  CHECK(bed->box.position.x == Approx(-0.91f).margin(1e-5));
  CHECK(bed->box.size.z == Approx(0.99f));
}

TEST_CASE("a room without a ceiling gets the default height", "[front]") {
  ScratchDir dir("front_no_ceiling");
  const std::string text = replaced(slurp(kTiny / "house.json"),
                                    R"({"ref": "m-ceil-bed", "instanceid": "mesh/1", "pos": [0, 0, 0], "rot": [0, 0, 0, 1], "scale": [1, 1, 1]},)",
                                    "");
  const fs::path house = writeIn(dir.path, "open-top.json", replaced(text, R"("uid": "house-tiny",)", ""));
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  FrontReadOptions opt{"bedroom"};
  opt.default_height = 2.4f;
  const auto rooms = readFrontHouse(house, db, ClassTable::load("bedroom"), opt, nullptr);
  REQUIRE(rooms.size() == 1);
  CHECK(rooms[0].height == Approx(2.4f));
  CHECK(rooms[0].scene_id == "open-top_MasterBedroom-101");  // no uid: the file stem
}

TEST_CASE("bad 3D-FRONT input fails with the file and field", "[front]") {
  ScratchDir dir("front_bad_input");
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  const ClassTable bedroom = ClassTable::load("bedroom");
  const FrontReadOptions opt{"bedroom"};
  const std::string good = slurp(kTiny / "house.json");
  auto read = [&](const fs::path& p) { return readFrontHouse(p, db, bedroom, opt, nullptr); };

  SECTION("malformed JSON") {
    const fs::path p = writeIn(dir.path, "broken.json", "{\n  \"uid\": \"x\",\n  \"furniture\": [,]\n}\n");
    const std::string msg = messageOf<FormatError>([&] { read(p); });
    CHECK_THAT(msg, Catch::Contains("broken.json") && Catch::Contains("line 3"));
  }
  SECTION("NaN position") {
    const fs::path p = writeIn(dir.path, "nan.json", replaced(good, "[2.0, 0.0, 4.0]", "[NaN, 0.0, 4.0]"));
    const std::string msg = messageOf<FormatError>([&] { read(p); });
    CHECK_THAT(msg, Catch::Contains("nan.json") && Catch::Contains("scene.room[0].children[2].pos"));
  }
  SECTION("infinite scale and overflowing numbers") {
    const fs::path p = writeIn(dir.path, "inf.json", replaced(good, "[1.1, 1.0, 0.9]", "[1.1, -Infinity, 0.9]"));
    CHECK_THAT(messageOf<FormatError>([&] { read(p); }), Catch::Contains("scene.room[0].children[2].scale"));
    const fs::path q = writeIn(dir.path, "big.json", replaced(good, "[1.1, 1.0, 0.9]", "[1.1, 1e999, 0.9]"));
    CHECK_THAT(messageOf<FormatError>([&] { read(q); }), Catch::Contains("big.json"));
  }
  SECTION("NaN in a floor vertex") {
    const fs::path p = writeIn(dir.path, "nanxyz.json", replaced(good, "[1, 0, 2,  5, 0, 2", "[1, 0, NaN,  5, 0, 2"));
    CHECK_THAT(messageOf<FormatError>([&] { read(p); }), Catch::Contains("mesh[0].xyz[2]"));
  }
  SECTION("face index out of range") {
    const fs::path p = writeIn(dir.path, "faces.json", replaced(good, "[0, 2, 1,  0, 3, 2]", "[0, 2, 1,  0, 4, 2]"));
    CHECK_THAT(messageOf<FormatError>([&] { read(p); }), Catch::Contains("mesh[0].faces[4]"));
  }
  SECTION("a folded floor is not a simple polygon") {
    // The second triangle folds back over the first: the outline passes (4, 0) twice.
    const std::string folded = R"("xyz": [0, 0, 0,  4, 0, 0,  0, 0, 4,  1, 0, 1], "faces": [0, 1, 2,  1, 2, 3])";
    const fs::path p = writeIn(dir.path, "folded.json",
        replaced(good, R"("xyz": [1, 0, 2,  5, 0, 2,  5, 0, 5,  1, 0, 5], "faces": [0, 2, 1,  0, 3, 2])", folded));
    const std::string msg = messageOf<FormatError>([&] { read(p); });
    CHECK_THAT(msg, Catch::Contains("folded.json") && Catch::Contains("house-tiny") &&
                        Catch::Contains("scene.room[0]") && Catch::Contains("simple polygon"));
  }
  SECTION("floors split along a diagonal or touching at a point") {
    const std::string bowtie = R"("xyz": [1, 0, 2,  5, 0, 5,  5, 0, 2,  1, 0, 5], "faces": [0, 1, 2,  0, 1, 3])";
    const fs::path p = writeIn(dir.path, "bowtie.json",
        replaced(good, R"("xyz": [1, 0, 2,  5, 0, 2,  5, 0, 5,  1, 0, 5], "faces": [0, 2, 1,  0, 3, 2])", bowtie));
    const auto rooms = read(p);  // two triangles sharing the other diagonal: the square
    REQUIRE(rooms.size() == 1);
    CHECK(rooms[0].floor.size() == 4);
    const std::string pinch = R"("xyz": [1, 0, 2,  3, 0, 3.5,  1, 0, 5,  5, 0, 2,  5, 0, 5], "faces": [0, 1, 2,  1, 3, 4])";
    const fs::path q = writeIn(dir.path, "pinch.json",
        replaced(good, R"("xyz": [1, 0, 2,  5, 0, 2,  5, 0, 5,  1, 0, 5], "faces": [0, 2, 1,  0, 3, 2])", pinch));
    const auto pinched = read(q);  // two triangles touching at a point: the loops stay apart
    REQUIRE(pinched.size() == 1);
    CHECK(pinched[0].floor.size() == 3);
  }
  SECTION("missing file, bad room type") {
    CHECK_THROWS_AS(read(dir.path / "absent.json"), IoError);
    const FrontReadOptions shelf{"shelf"};
    CHECK_THROWS_AS(readFrontHouse(kTiny / "house.json", db, bedroom, shelf, nullptr), ConfigError);
    const FrontReadOptions living{"livingroom"};
    CHECK_THROWS_AS(readFrontHouse(kTiny / "house.json", db, bedroom, living, nullptr), ConfigError);
  }
  SECTION("wrong shapes") {
    CHECK_THROWS_AS(read(writeIn(dir.path, "list.json", "[1, 2]")), FormatError);
    CHECK_THROWS_AS(read(writeIn(dir.path, "noscene.json", R"({"uid": "a"})")), FormatError);
    CHECK_THROWS_AS(read(writeIn(dir.path, "rooms.json", R"({"scene": {"room": 5}})")), FormatError);
    CHECK_THROWS_AS(read(writeIn(dir.path, "rot.json", replaced(good, "[0, 0.70710678, 0, 0.70710678]", "[0, 0, 0, 0]"))),
                    FormatError);
    CHECK_THROWS_AS(read(writeIn(dir.path, "pos.json", replaced(good, "[2.0, 0.0, 4.0]", "[2.0, 0.0]"))), FormatError);
  }
}

TEST_CASE("mangled houses never escape as anything but voxscene errors", "[front]") {
  ScratchDir dir("front_mangled");
  const FutureDatabase db = FutureDatabase::open(kTiny / "future");
  const ClassTable bedroom = ClassTable::load("bedroom");
  const FrontReadOptions opt{"bedroom"};
  const std::string good = slurp(kTiny / "house.json");
  std::mt19937 rng(7);
  const std::string junk = "{}[],:\"0-9.eNa tfu";
  int errors = 0, others = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = good;
    if (trial % 3 == 0) {
      text.resize(rng() % text.size());  // truncated
    } else {
      for (int k = 0; k < 1 + trial % 4; ++k) text[rng() % text.size()] = junk[rng() % junk.size()];
    }
    const fs::path p = writeIn(dir.path, "m.json", text);
    try {
      readFrontHouse(p, db, bedroom, opt, nullptr);
    } catch (const Error&) {
      ++errors;
    } catch (...) {
      ++others;
    }
  }
  CHECK(others == 0);
  CHECK(errors > 0);
}

TEST_CASE("house lists are files or sorted folders", "[front]") {
  ScratchDir dir("front_house_lists");
  writeIn(dir.path, "b.json", "{}");
  writeIn(dir.path, "a.json", "{}");
  writeIn(dir.path, "notes.txt", "");
  fs::create_directories(dir.path / "sub.json");
  const auto list = listFrontHouses(dir.path);
  REQUIRE(list.size() == 2);
  CHECK(list[0].filename() == "a.json");
  CHECK(list[1].filename() == "b.json");
  CHECK(listFrontHouses(dir.path / "b.json") == std::vector<fs::path>{dir.path / "b.json"});
  CHECK(listFrontHouses(kTiny) == std::vector<fs::path>{kTiny / "house.json"});
  CHECK_THROWS_AS(listFrontHouses(dir.path / "absent"), IoError);
}
