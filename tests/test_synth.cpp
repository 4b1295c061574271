// synth: invariants of generated scenes, read back through the 3D-FRONT reader and the
// room voxelizer, on a tiny CAD folder of inline boxes.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <catch2/catch.hpp>

#include "synth/synth_detail.h"
#include "test_cli_run.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/config.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/front_reader.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/synth/noise.h"
#include "voxscene/synth/synth.h"
#include "voxscene/voxel/room_voxelizer.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// A CAD folder of boxes: {id, category, width, height, depth} (metres, bottom at y = 0).
fs::path tinyCad() {
  static const ScratchDir cad("synth_cad");  // shared by the tests, removed at exit
  static const fs::path root = [] {
    const fs::path& r = cad.path;
    struct M {
      const char* id;
      const char* category;
      float w, h, d;
    };
    const M models[] = {
        {"bed-a", "King-size Bed", 1.6f, 0.5f, 2.0f},      {"bed-b", "King-size Bed", 1.4f, 0.6f, 2.0f},
        {"bed-c", "Single bed", 1.0f, 0.5f, 2.0f},         {"ns-a", "Nightstand", 0.45f, 0.5f, 0.4f},
        {"ns-b", "Nightstand", 0.5f, 0.55f, 0.4f},         {"wardrobe-a", "Wardrobe", 1.2f, 2.0f, 0.6f},
        {"wardrobe-b", "Wardrobe", 1.0f, 2.1f, 0.55f},     {"desk-a", "Desk", 1.2f, 0.75f, 0.6f},
        {"chair-a", "Lounge Chair / Cafe Chair / Office Chair", 0.5f, 0.9f, 0.5f},
        {"lamp-a", "Pendant Lamp", 0.4f, 0.5f, 0.4f},      {"lamp-b", "Ceiling Lamp", 0.5f, 0.15f, 0.5f},
        {"sofa-a", "Three-Seat / Multi-seat Sofa", 2.0f, 0.8f, 0.9f},
        {"ct-a", "Coffee Table", 1.0f, 0.45f, 0.6f},       {"tv-a", "TV Stand", 1.6f, 0.5f, 0.4f},
        {"table-a", "Dining Table", 1.6f, 0.75f, 0.9f},    {"dchair-a", "Dining Chair", 0.45f, 0.9f, 0.5f},
        {"book-a", "Book", 0.04f, 0.24f, 0.17f},           {"book-b", "Book", 0.03f, 0.2f, 0.15f},
        {"bottle-a", "Bottle", 0.08f, 0.3f, 0.08f},        {"cup-a", "Cup", 0.09f, 0.1f, 0.09f},
        {"bowl-a", "Bowl", 0.16f, 0.07f, 0.16f},           {"jar-a", "Jar", 0.1f, 0.16f, 0.1f},
        {"plant-a", "Plant", 0.15f, 0.2f, 0.15f}};
    Json info = Json::array();
    for (const auto& m : models) {
      fs::create_directories(r / m.id);
      writeObj(r / m.id / "raw_model.obj", testmesh::box({-m.w / 2, 0, -m.d / 2}, {m.w / 2, m.h, m.d / 2}));
      info.push_back(Json{{"model_id", m.id}, {"super-category", nullptr}, {"category", m.category},
                          {"style", nullptr}, {"theme", nullptr}, {"material", nullptr}});
    }
    // An open-front catalog shelf: two sides, a back, three boards (tops off the lattice).
    Mesh shelf = testmesh::box({-0.4f, 0, -0.175f}, {-0.38f, 0.9f, 0.175f});
    shelf.append(testmesh::box({0.38f, 0, -0.175f}, {0.4f, 0.9f, 0.175f}));
    shelf.append(testmesh::box({-0.38f, 0, -0.175f}, {0.38f, 0.9f, -0.16f}));
    for (float y : {0.f, 0.42f, 0.86f}) shelf.append(testmesh::box({-0.38f, y, -0.16f}, {0.38f, y + 0.035f, 0.175f}));
    fs::create_directories(r / "shelf-a");
    writeObj(r / "shelf-a" / "raw_model.obj", shelf);
    info.push_back(Json{{"model_id", "shelf-a"}, {"super-category", nullptr}, {"category", "Shelf"},
                        {"style", nullptr}, {"theme", nullptr}, {"material", nullptr}});
    writeJsonFileAtomic(r / "model_info.json", info);
    return r;
  }();
  return root;
}

SynthOptions options(const std::string& room_type, const fs::path& out, int count = 4, int threads = 2) {
  SynthOptions o;
  o.room_type = room_type;
  o.count = count;
  o.seed = 7;
  o.future = tinyCad();
  o.out = out;
  o.threads = threads;
  return o;
}

std::map<std::string, std::string> filesOf(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out[fs::relative(e.path(), dir).string()] = ss.str();
  }
  return out;
}

// Reads every house of a synth output; checks one room a house and the anchors.
std::vector<RoomScene> readAll(const fs::path& out, const std::string& room_type, const SynthResult& r) {
  const FutureDatabase db = FutureDatabase::open(out / "future");
  const ClassTable table = ClassTable::load(room_type);
  const auto gt = readAnchors(out / "anchors" / "gt.json");
  REQUIRE(gt.size() == r.scenes.size());
  std::vector<RoomScene> scenes;
  for (std::size_t i = 0; i < r.scenes.size(); ++i) {
    FrontReadReport rep;
    auto rooms = readFrontHouse(out / r.scenes[i].house_file, db, table, FrontReadOptions{room_type}, &rep);
    REQUIRE(rooms.size() == 1);
    CHECK(rep.skipped.empty());
    const RoomScene& s = rooms[0];
    CHECK(s.scene_id == r.scenes[i].scene_id);
    CHECK(gt[i].scene_id == s.scene_id);
    REQUIRE(gt[i].objects.size() == s.objects.size());
    REQUIRE(gt[i].structure.size() == s.structure.size());
    // The anchors are in the reader's room frame.
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      CHECK(gt[i].objects[k].category == s.objects[k].category);
      CHECK(glm::length(gt[i].objects[k].position - s.objects[k].box.position) < 1e-3f);
      CHECK(glm::length(gt[i].objects[k].size - s.objects[k].box.size) < 1e-3f);
      CHECK(std::abs(wrapAngle(gt[i].objects[k].angle - s.objects[k].box.angle)) < 1e-3f);
    }
    REQUIRE(gt[i].floor.size() == s.floor.size());
    CHECK(std::abs(gt[i].height - s.height) < 1e-4f);
    scenes.push_back(std::move(rooms[0]));
  }
  return scenes;
}

// Every object keeps >= 95 % of its voxels in the room grid: nothing contested, nothing
// in the walls. For shelves, voxels lost to the structure (the board under an item)
// do not count; voxels lost to other items do. (Room furniture stands flush with walls
// and each other, so its surface voxels are contested: rooms are checked at mesh level,
// checkBoxesApart and checkMeshesApart.)
void checkVoxels(const RoomScene& s, const std::string& config, bool shelf) {
  const ProjectConfig cfg = loadConfig(configsDir() / config);
  const ClassTable table = ClassTable::load(s.room_type);
  const RoomGrid g = voxelizeRoom(s, cfg.voxel, table.classes(), 1);
  Lattice lat;
  lat.voxel_size = cfg.voxel.voxel_size;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const OccupancyGrid occ = voxelizeMesh(s.objects[i].worldMesh(), lat, voxelizeOptions(cfg.voxel));
    std::size_t in = 0, lost = 0;
    for (int z = 0; z < occ.dims.z; ++z)
      for (int y = 0; y < occ.dims.y; ++y)
        for (int x = 0; x < occ.dims.x; ++x) {
          if (!occ.data[occ.offset(x, y, z)]) continue;
          const glm::ivec3 ijk = occ.lo + glm::ivec3(x, y, z);
          if (!g.grid.contains(ijk)) continue;
          ++in;
          const std::int32_t id = g.grid.id(ijk);
          if (id == static_cast<std::int32_t>(i) + 1) continue;
          if (shelf && id == InstanceGrid::kStructure) continue;
          ++lost;
        }
    INFO(s.scene_id << " object " << i << " (" << s.objects[i].category << "): " << lost << " of " << in
                    << " voxels lost");
    REQUIRE(in > 0);
    CHECK(lost <= in / 20);
  }
}

// Room furniture may stand flush but never in each other. The tiny folder's
// models are solid boxes, so there the boxes are the meshes: every pair overlaps by at
// most the contact world's 5 mm tolerance on some axis.
void checkBoxesApart(const RoomScene& s) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    for (std::size_t j = i + 1; j < s.objects.size(); ++j) {
      Aabb a, b;
      for (const auto& c : s.objects[i].box.corners()) a.add(c);
      for (const auto& c : s.objects[j].box.corners()) b.add(c);
      const glm::vec3 o = glm::min(a.hi, b.hi) - glm::max(a.lo, b.lo);
      INFO(s.scene_id << " " << s.objects[i].category << " / " << s.objects[j].category << " overlap " << o.x << ", "
                      << o.y << ", " << o.z);
      CHECK(std::min({o.x, o.y, o.z}) <= 0.0055f);
    }
}

// Any meshes, at the evaluation's pitch (2 cm solids, room lattice): after one voxel
// of erosion (the surface band reaches 1.7 cm out of a mesh) no two objects share a
// voxel, so none reaches more than about 2.5 cm into another; touching passes.
void checkMeshesApart(const RoomScene& s) {
  Lattice lat;
  lat.voxel_size = 0.02f;
  std::vector<OccupancyGrid> core;
  for (const auto& o : s.objects) {
    const OccupancyGrid g = voxelizeMesh(o.worldMesh(), lat);
    OccupancyGrid e(g.lo, g.dims, 0);
    for (int z = 1; z + 1 < g.dims.z; ++z)
      for (int y = 1; y + 1 < g.dims.y; ++y)
        for (int x = 1; x + 1 < g.dims.x; ++x) {
          bool all = true;
          for (const glm::ivec3 d : {glm::ivec3(0), glm::ivec3(1, 0, 0), glm::ivec3(-1, 0, 0), glm::ivec3(0, 1, 0),
                                     glm::ivec3(0, -1, 0), glm::ivec3(0, 0, 1), glm::ivec3(0, 0, -1)})
            all = all && g.data[g.offset(x + d.x, y + d.y, z + d.z)];
          e.data[e.offset(x, y, z)] = all;
        }
    core.push_back(std::move(e));
  }
  for (std::size_t i = 0; i < core.size(); ++i)
    for (std::size_t j = i + 1; j < core.size(); ++j) {
      std::size_t shared = 0;
      forEachShared(core[i], core[j], [&](const glm::ivec3& ijk) { shared += core[i].at(ijk) && core[j].at(ijk); });
      INFO(s.scene_id << " " << s.objects[i].category << " / " << s.objects[j].category << ": " << shared
                      << " shared core voxels");
      CHECK(shared == 0);
    }
}

void checkInsideFloor(const RoomScene& s) {
  for (const auto& o : s.objects)
    for (const auto& c : o.box.corners()) {
      INFO(s.scene_id << " " << o.category << " corner " << c.x << ", " << c.z);
      // Corners pulled 1 mm towards the centre, so a box flush with a wall passes.
      const glm::vec3 in = c + 0.001f * glm::normalize(o.box.position - c);
      CHECK(pointInPolygon(s.floor, {in.x, in.z}));
      CHECK(c.y >= -1e-4f);
      CHECK(c.y <= s.height + 1e-4f);
    }
  // Nor does an L-shaped room's inner corner reach into a footprint.
  for (const auto& o : s.objects)
    for (const auto& v : s.floor) {
      const glm::vec3 l = o.box.toLocal(glm::vec3(v.x, o.box.position.y, v.y));
      INFO(s.scene_id << " " << o.category << " over floor vertex " << v.x << ", " << v.y);
      CHECK_FALSE((std::abs(l.x) < o.box.size.x - 1e-3f && std::abs(l.z) < o.box.size.z - 1e-3f));
    }
}

// x/z gap between two boxes turned by quarter turns (0 when they overlap).
float footprintGap(const Box& a, const Box& b) {
  Aabb p, q;
  for (const auto& c : a.corners()) p.add(c);
  for (const auto& c : b.corners()) q.add(c);
  const float dx = std::max({p.lo.x - q.hi.x, q.lo.x - p.hi.x, 0.f});
  const float dz = std::max({p.lo.z - q.hi.z, q.lo.z - p.hi.z, 0.f});
  return std::sqrt(dx * dx + dz * dz);
}

// Distance from an object's back (the -Z face's centre) to the nearest wall.
float backToWall(const RoomScene& s, const Box& b) {
  const glm::vec3 back = b.toWorld(glm::vec3(0.f, 0.f, -b.size.z));
  float best = 1e30f;
  for (std::size_t i = 0; i < s.floor.size(); ++i) {
    const glm::vec2 a = s.floor[i], d = s.floor[(i + 1) % s.floor.size()] - a;
    const float t = std::clamp(glm::dot(glm::vec2(back.x, back.z) - a, d) / glm::dot(d, d), 0.f, 1.f);
    best = std::min(best, glm::length(glm::vec2(back.x, back.z) - (a + t * d)));
  }
  return best;
}

}  // namespace

TEST_CASE("synth bedrooms: readable, not interpenetrating, inside the floor, a bed each", "[synth]") {
  ScratchDir scratch("synth_bedroom");
  const fs::path& out = scratch.path;
  const SynthResult r = runSynth(options("bedroom", out, 5));
  REQUIRE(r.scenes.size() == 5);
  const auto scenes = readAll(out, "bedroom", r);
  for (const auto& s : scenes) {
    CHECK(s.objects.size() >= 3);
    CHECK(s.objects.size() <= 13);
    const int beds = static_cast<int>(std::count_if(s.objects.begin(), s.objects.end(), [](const SceneObject& o) {
      return o.category == "double_bed" || o.category == "single_bed" || o.category == "kids_bed";
    }));
    CHECK(beds >= 1);
    checkInsideFloor(s);
    checkBoxesApart(s);
    checkMeshesApart(s);
    // Lamps hang from the ceiling.
    for (const auto& o : s.objects)
      if (o.category == "pendant_lamp" || o.category == "ceiling_lamp")
        CHECK(std::abs(o.box.position.y + o.box.size.y - s.height) < 1e-3f);
  }
  // Beds stand with their headboard (-Z, the back) at a wall.
  CHECK(r.stats.at("beds_against_wall_share") == 1.0);
  // Noisy anchors exist for every profile and read back.
  for (const char* p : {"exact", "jitter", "heavy", "crowd"}) {
    const auto a = readAnchors(out / "anchors" / (std::string(p) + ".json"));
    CHECK(a.size() == 5);
  }
}

TEST_CASE("synth living and dining rooms read back, not interpenetrating", "[synth]") {
  for (const char* rt : {"livingroom", "diningroom"}) {
    ScratchDir scratch(std::string("synth_") + rt);
    const fs::path& out = scratch.path;
    const SynthResult r = runSynth(options(rt, out, 3));
    const auto scenes = readAll(out, rt, r);
    for (const auto& s : scenes) {
      CHECK(s.objects.size() >= 3);
      CHECK(s.objects.size() <= 21);
      checkInsideFloor(s);
      checkBoxesApart(s);
      checkMeshesApart(s);
    }
  }
}

TEST_CASE("synth rooms are tight: flush against walls and beside each other", "[synth]") {
  ScratchDir scratch("synth_tight");
  const fs::path& out = scratch.path;
  const SynthResult r = runSynth(options("bedroom", out, 30));
  const auto scenes = readAll(out, "bedroom", r);
  int nightstands = 0, flush = 0, wall_items = 0, two_wardrobes = 0, side_by_side = 0;
  for (const auto& s : scenes) {
    // The floors are drawn for the bed: the tiny folder's beds (1.0–1.6 m x 2 m) and
    // nightstands give rooms of at most (1.6 + 2 x 0.5 + 0.1 + 0.6 + 1.2) x (2 + 0.9 + 1.2) m.
    CHECK(std::abs(signedArea(s.floor)) <= 4.5 * 4.1 + 1e-3);
    std::vector<const SceneObject*> wardrobes;
    for (const auto& o : s.objects) {
      const std::string& c = o.category;
      // Headboards, wardrobes, desks and TV stands: their backs 0–2 cm from a wall.
      if (c == "double_bed" || c == "single_bed" || c == "kids_bed" || c == "wardrobe" || c == "desk" ||
          c == "tv_stand") {
        ++wall_items;
        INFO(s.scene_id << " " << c << " back " << backToWall(s, o.box) << " m from the wall");
        CHECK(backToWall(s, o.box) <= 0.02f);
      }
      if (c == "nightstand") {
        ++nightstands;
        float gap = 1e9f;
        for (const auto& b : s.objects)
          if (b.category == "double_bed" || b.category == "single_bed" || b.category == "kids_bed")
            gap = std::min(gap, footprintGap(o.box, b.box));
        flush += gap <= 0.02f;
      }
      if (c == "wardrobe") wardrobes.push_back(&o);
    }
    if (wardrobes.size() < 2) continue;
    ++two_wardrobes;
    bool beside = false;
    for (std::size_t i = 0; i < wardrobes.size(); ++i)
      for (std::size_t j = i + 1; j < wardrobes.size(); ++j)
        beside = beside || footprintGap(wardrobes[i]->box, wardrobes[j]->box) <= 0.02f;
    side_by_side += beside;
  }
  REQUIRE(wall_items >= 12);
  REQUIRE(nightstands >= 6);
  // A nightstand touches its bed unless the wall or a wardrobe is in the way.
  CHECK(flush >= 0.75 * nightstands);
  // Two wardrobes in a room mostly stand side by side.
  REQUIRE(two_wardrobes >= 1);
  INFO(side_by_side << " of " << two_wardrobes << " rooms with two wardrobes have them side by side");
  CHECK(side_by_side >= 0.5 * two_wardrobes);
}

// A table (top at 0.72–0.75 m on four legs) and a chair (seat at 0.43–0.47 m, back at
// its rear up to 0.92 m), front +Z, bottoms at y = 0: a chair may go under the top until
// its back meets the top's edge.
TEST_CASE("contact world: flush boxes pass, a chair goes under the table until its back meets it", "[synth]") {
  ScratchDir scratch("synth_contact_cad");
  const fs::path& root = scratch.path;
  Mesh table = testmesh::box({-0.6f, 0.72f, -0.4f}, {0.6f, 0.75f, 0.4f});
  for (float x : {-0.6f, 0.55f})
    for (float z : {-0.4f, 0.35f}) table.append(testmesh::box({x, 0.f, z}, {x + 0.05f, 0.72f, z + 0.05f}));
  Mesh chair = testmesh::box({-0.225f, 0.43f, -0.225f}, {0.225f, 0.47f, 0.225f});
  chair.append(testmesh::box({-0.225f, 0.47f, -0.225f}, {0.225f, 0.92f, -0.185f}));
  for (float x : {-0.225f, 0.19f})
    for (float z : {-0.225f, 0.19f}) chair.append(testmesh::box({x, 0.f, z}, {x + 0.035f, 0.43f, z + 0.035f}));
  const Mesh block = testmesh::box({-0.3f, 0.f, -0.3f}, {0.3f, 0.8f, 0.3f});
  Json info = Json::array();
  for (const auto& [id, mesh] : std::vector<std::pair<std::string, const Mesh*>>{
           {"table-t", &table}, {"chair-t", &chair}, {"block-t", &block}}) {
    fs::create_directories(root / id);
    writeObj(root / id / "raw_model.obj", *mesh);
    info.push_back(Json{{"model_id", id}, {"super-category", nullptr}, {"category", "Dining Table"},
                        {"style", nullptr}, {"theme", nullptr}, {"material", nullptr}});
  }
  writeJsonFileAtomic(root / "model_info.json", info);
  const FutureDatabase db = FutureDatabase::open(root);
  synth::VoxelCache cores(db, 0.01f, VoxelizeOptions{}, 1, true);
  const synth::ModelEntry t{"table-t", "dining_table", table.bounds()}, c{"chair-t", "dining_chair", chair.bounds()},
      b{"block-t", "cabinet", block.bounds()};
  auto item = [](const synth::ModelEntry& m, int k, glm::ivec3 shift) {
    synth::ContactWorld::Item it;
    it.model = &m;
    it.k = k;
    it.shift = shift;
    const Box box = synth::placementBox(m.bounds, k, glm::vec3(shift) * 0.01f, m.cls);
    for (const auto& corner : box.corners()) it.box.add(corner);
    return it;
  };
  synth::ContactWorld world(cores, 0.005f);
  world.add(item(t, 0, {0, 0, 0}));
  // tuck = how far the seat's front is under the top's edge (z = -0.4): the chair's
  // centre at z = tuck - 0.625, its back's front face at tuck - 0.81.
  CHECK(world.fits(item(c, 0, {0, 0, -32})));   // tuck 0.305: seat under the top, back 10 cm clear
  CHECK(world.fits(item(c, 0, {0, 0, -22})));   // tuck 0.405: the back 5 mm from the edge
  CHECK_FALSE(world.fits(item(c, 0, {0, 0, -19})));  // tuck 0.435: the back 2.5 cm into the top
  CHECK_FALSE(world.fits(item(c, 0, {0, 0, 0})));    // in the middle of the table
  // At the table's end, 0.75 m left of its centre: turned to face it (k = 1 faces +x)
  // the seat's front is 7.5 cm under the top, clear of the legs; facing away, its back
  // stands in the top.
  CHECK(world.fits(item(c, 1, {-75, 0, 0})));
  CHECK_FALSE(world.fits(item(c, 3, {-75, 0, 0})));
  // Solid blocks: flush passes (boxes), 2 cm into each other fails (meshes).
  synth::ContactWorld blocks(cores, 0.005f);
  blocks.add(item(b, 0, {0, 0, 0}));
  CHECK(blocks.fits(item(b, 0, {60, 0, 0})));
  CHECK(blocks.fits(item(b, 2, {0, 0, 61})));
  CHECK_FALSE(blocks.fits(item(b, 0, {58, 0, 0})));
  CHECK(blocks.fits(item(b, 0, {0, 80, 0})));  // stacked: touching in y
}

TEST_CASE("turned voxel grids equal the voxelised turned mesh", "[synth]") {
  // An asymmetric mesh off the lattice's planes.
  Mesh m = testmesh::box({-0.213f, 0.f, -0.117f}, {0.331f, 0.093f, 0.254f});
  m.append(testmesh::box({0.151f, 0.093f, -0.117f}, {0.331f, 0.417f, 0.017f}));
  Lattice lat;
  lat.voxel_size = 0.02f;
  const OccupancyGrid g0 = voxelizeMesh(m, lat);
  for (int k = 1; k < 4; ++k) {
    Mesh turned = m;
    turned.transform(synth::quarterMatrix(k));
    const OccupancyGrid want = voxelizeMesh(turned, lat), got = synth::turnGrid(g0, k);
    INFO("k = " << k);
    CHECK(got.lo == want.lo);
    REQUIRE(got.dims == want.dims);
    CHECK(got.data == want.data);
  }
}

TEST_CASE("footprints inside the floor: corners inside and no outline edge through them", "[synth]") {
  const Polygon2 u = normalisePolygon({{0, 0}, {6, 0}, {6, 4}, {4, 4}, {4, 1}, {2, 1}, {2, 4}, {0, 4}});
  auto rect = [](float x0, float z0, float x1, float z1) {
    Aabb a;
    a.add(glm::vec3(x0, 0.f, z0));
    a.add(glm::vec3(x1, 1.f, z1));
    return a;
  };
  CHECK(synth::footprintInFloor(u, rect(0.5f, 0.2f, 5.5f, 0.9f)));
  CHECK(synth::footprintInFloor(u, rect(0.f + 1e-3f, 1.f, 2.f - 1e-3f, 4.f - 1e-3f)));  // flush with three walls
  CHECK_FALSE(synth::footprintInFloor(u, rect(1.f, 2.f, 5.f, 3.f)));  // corners in the arms, across the notch
  CHECK_FALSE(synth::footprintInFloor(u, rect(1.f, 0.5f, 3.f, 1.5f)));  // a corner in the notch
  CHECK_FALSE(synth::footprintInFloor(u, rect(-0.1f, 0.5f, 1.f, 1.f)));  // through the outer wall
}

TEST_CASE("synth shelves: items rest on boards, the shelf is structure", "[synth]") {
  ScratchDir scratch("synth_shelf");
  const fs::path& out = scratch.path;
  const SynthResult r = runSynth(options("shelf", out, 6));
  const auto scenes = readAll(out, "shelf", r);
  int catalog = 0;
  for (const auto& s : scenes) {
    catalog += s.structure.at(0).model_id == "shelf-a";
    REQUIRE(s.structure.size() == 1);
    CHECK(s.structure[0].category == "largeshelf");
    CHECK(s.objects.size() >= 3);
    CHECK(s.objects.size() <= 20);
    // Board tops: the y of upward faces of the shelf mesh.
    const Mesh shelf = s.structure[0].worldMesh();
    std::set<float> tops;
    for (std::size_t t = 0; t < shelf.triangles.size(); ++t) {
      const auto& tri = shelf.triangles[t];
      const glm::vec3 a = shelf.vertices[tri.x], b = shelf.vertices[tri.y], c = shelf.vertices[tri.z];
      const glm::vec3 n = glm::cross(b - a, c - a);
      if (n.y > 0 && std::abs(n.x) < 1e-6f && std::abs(n.z) < 1e-6f) tops.insert(a.y);
    }
    const Box& sb = s.structure[0].box;
    for (const auto& o : s.objects) {
      const float bottom = o.box.position.y - o.box.size.y;
      const bool on_board = std::any_of(tops.begin(), tops.end(), [&](float y) { return std::abs(y - bottom) < 2e-3f; });
      INFO(s.scene_id << " " << o.category << " bottom " << bottom);
      CHECK(on_board);
      for (const auto& c : o.box.corners()) CHECK(sb.contains(c, 1e-3f));
    }
    checkVoxels(s, "shelf_cpu.json", true);
  }
  // Both kinds of shelf: the catalog one (boards found in its voxels) and parametric ones.
  CHECK(catalog >= 1);
  CHECK(catalog < 6);
  // The structure's mesh path in the anchors points at the written model.
  const auto gt = readAnchors(out / "anchors" / "gt.json");
  REQUIRE(!gt[0].structure.empty());
  CHECK(fs::exists(gt[0].structure[0].mesh));
}

TEST_CASE("synth is deterministic in the seed, whatever the threads", "[synth]") {
  ScratchDir da("synth_det_a"), db("synth_det_b"), dc("synth_det_c");
  const fs::path &a = da.path, &b = db.path, &c = dc.path;
  runSynth(options("bedroom", a, 4, 1));
  runSynth(options("bedroom", b, 4, 2));
  auto oc = options("bedroom", c, 4, 2);
  oc.seed = 8;
  runSynth(oc);
  const auto fa = filesOf(a), fb = filesOf(b), fc = filesOf(c);
  REQUIRE(fa.size() == fb.size());
  for (const auto& [name, bytes] : fa) {
    INFO(name);
    REQUIRE(fb.count(name));
    CHECK(fb.at(name) == bytes);
  }
  CHECK(fa.at("anchors/gt.json") != fc.at("anchors/gt.json"));
}

TEST_CASE("synth splits and the model hold-out", "[synth]") {
  ScratchDir scratch("synth_splits");
  const fs::path& out = scratch.path;
  auto o = options("bedroom", out, 10);
  o.holdout_share = 0.5f;
  const SynthResult r = runSynth(o);
  const Json splits = readJsonFile(out / "splits.json");
  CHECK(splits["train"].size() + splits["val"].size() + splits["test"].size() == 10);
  CHECK(splits["test"].size() >= 1);
  CHECK(splits["val"].size() >= 1);
  const Json holdout = readJsonFile(out / "holdout.json");
  std::set<std::string> held;
  for (const auto& [cls, ids] : holdout["models"].items())
    for (const auto& id : ids) held.insert(id.get<std::string>());
  CHECK(!held.empty());
  const FutureDatabase db = FutureDatabase::open(out / "future");
  const ClassTable table = ClassTable::load("bedroom");
  for (const auto& sc : r.scenes) {
    if (sc.split == "test") continue;
    for (const auto& room : readFrontHouse(out / sc.house_file, db, table, FrontReadOptions{"bedroom"}))
      for (const auto& obj : room.objects) {
        INFO(sc.scene_id << " uses " << obj.model_id);
        CHECK(held.count(obj.model_id) == 0);
      }
  }
}

TEST_CASE("synth rejects bad options and CAD folders without the needed classes", "[synth]") {
  ScratchDir scratch("synth_bad");
  const fs::path& out = scratch.path;
  auto o = options("kitchen", out);
  CHECK_THROWS_AS(runSynth(o), ConfigError);
  o = options("bedroom", out);
  o.count = 0;
  CHECK_THROWS_AS(runSynth(o), ConfigError);
  // The front_tiny fixture has beds but no sofa.
  o = options("livingroom", out);
  o.future = fs::path(VOXSCENE_TEST_DATA) / "front_tiny" / "future";
  CHECK_THROWS_WITH(runSynth(o), Catch::Contains("sofa"));
}

TEST_CASE("noise profiles: exact is the identity, heavy flips and pushes", "[synth]") {
  const auto profiles = loadNoiseProfiles(configsDir() / "noise_profiles.json");
  auto find = [&](const std::string& n) {
    return *std::find_if(profiles.begin(), profiles.end(), [&](const NoiseProfile& p) { return p.name == n; });
  };
  std::vector<Box> boxes;
  for (int i = 0; i < 40; ++i) {
    Box b;
    b.position = glm::vec3(0.7f * (i % 8), 0.4f, 0.9f * (i / 8));
    b.size = glm::vec3(0.3f, 0.4f, 0.2f);
    b.category = "nightstand";
    boxes.push_back(b);
  }
  const auto exact = applyNoise(boxes, find("exact"), 1);
  for (std::size_t i = 0; i < boxes.size(); ++i) CHECK(exact[i].position == boxes[i].position);
  const auto j1 = applyNoise(boxes, find("jitter"), 1), j2 = applyNoise(boxes, find("jitter"), 1);
  double moved = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    CHECK(j1[i].position == j2[i].position);  // seeded
    moved += glm::length(j1[i].position - boxes[i].position);
    CHECK(std::abs(wrapAngle(j1[i].angle)) < 0.3f);  // no flips in jitter
  }
  CHECK(moved / boxes.size() > 0.01);
  CHECK(moved / boxes.size() < 0.2);
  const auto h = applyNoise(boxes, find("heavy"), 3);
  int flips = 0;
  for (const auto& b : h) flips += std::abs(wrapAngle(b.angle)) > 0.9f;
  CHECK(flips >= 1);
  CHECK(flips <= 20);
}

TEST_CASE("noise profile crowd: seeded, pulls each object 30 % towards its nearest neighbour", "[synth]") {
  const auto profiles = loadNoiseProfiles(configsDir() / "noise_profiles.json");
  const auto it = std::find_if(profiles.begin(), profiles.end(), [](const NoiseProfile& p) { return p.name == "crowd"; });
  REQUIRE(it != profiles.end());
  const NoiseProfile crowd = *it;
  CHECK(crowd.pull_fraction == Approx(0.3f));
  CHECK_FALSE(crowd.exact());
  // Determinism on a scattered scene.
  std::vector<Box> boxes;
  for (int i = 0; i < 12; ++i) {
    Box b;
    b.position = glm::vec3(0.9f * (i % 4) + 0.1f * (i % 3), 0.4f, 1.1f * (i / 4) + 0.05f * i);
    b.size = glm::vec3(0.3f, 0.4f, 0.25f);
    b.category = "cabinet";
    boxes.push_back(b);
  }
  const auto a = applyNoise(boxes, crowd, 11), b = applyNoise(boxes, crowd, 11), c = applyNoise(boxes, crowd, 12);
  REQUIRE(a.size() == boxes.size());
  bool differs = false;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    CHECK(a[i].position == b[i].position);
    CHECK(a[i].size == b[i].size);
    CHECK(a[i].angle == b[i].angle);
    CHECK(a[i].category == boxes[i].category);
    differs = differs || a[i].position != c[i].position || a[i].size != c[i].size;
  }
  CHECK(differs);

  // Two objects 2 m apart in x/z: each ends 30 % closer to where the other was.
  Box p, q;
  p.position = glm::vec3(0.f, 0.5f, 0.f);
  q.position = glm::vec3(1.2f, 0.3f, 1.6f);
  p.size = q.size = glm::vec3(0.4f, 0.5f, 0.3f);
  const std::vector<Box> two = {p, q};
  // Pure pull: exactly 0.3 of the way, both at once, y untouched.
  NoiseProfile pull;
  pull.name = "pull";
  pull.pull_fraction = 0.3f;
  CHECK_FALSE(pull.exact());
  const auto pp = applyNoise(two, pull, 5);
  CHECK(pp[0].position.x == Approx(0.36f));
  CHECK(pp[0].position.z == Approx(0.48f));
  CHECK(pp[1].position.x == Approx(0.84f));
  CHECK(pp[1].position.z == Approx(1.12f));
  CHECK(pp[0].position.y == p.position.y);
  CHECK(pp[1].position.y == q.position.y);
  CHECK(pp[0].size == p.size);
  CHECK(pp[0].angle == p.angle);
  // With crowd's jitter on top: the distance to the other's original centre is 70 % of
  // 2 m, up to the position noise (sigma 5 cm, so well within 0.25 m over many seeds).
  double mean = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto cc = applyNoise(two, crowd, static_cast<std::uint64_t>(seed));
    const float d = glm::length(glm::vec2(cc[0].position.x - q.position.x, cc[0].position.z - q.position.z));
    CHECK(std::abs(d - 1.4f) < 0.25f);
    mean += d;
  }
  CHECK(mean / seeds == Approx(1.4).margin(0.02));
  // The portable draws are Gaussian: the jitter of x has about crowd's sigma.
  double sum = 0, sum2 = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const double dx = applyNoise(two, crowd, static_cast<std::uint64_t>(seed))[0].position.x - 0.36;
    sum += dx;
    sum2 += dx * dx;
  }
  const double sd = std::sqrt(sum2 / seeds - (sum / seeds) * (sum / seeds));
  CHECK(sd == Approx(crowd.position_sigma).epsilon(0.2));
  // One object alone has nobody to be pulled to.
  CHECK(applyNoise({p}, pull, 5)[0].position == p.position);
}

TEST_CASE("bad noise profile files are ConfigErrors naming the key", "[synth]") {
  ScratchDir scratch("synth_noise");
  const fs::path& dir = scratch.path;
  writeJsonFileAtomic(dir / "a.json", Json{{"profiles", Json::array({Json{{"name", "x"}, {"flip_prob", 2.0}}})}});
  CHECK_THROWS_WITH(loadNoiseProfiles(dir / "a.json"), Catch::Contains("flip_prob"));
  writeJsonFileAtomic(dir / "b.json", Json{{"profiles", Json::array({Json{{"name", "x"}, {"sigma", 1.0}}})}});
  CHECK_THROWS_WITH(loadNoiseProfiles(dir / "b.json"), Catch::Contains("sigma"));
  // pull_fraction is a share of the way: [0, 1]; the message names file, profile and key.
  for (double bad : {-0.1, 1.5}) {
    writeJsonFileAtomic(dir / "c.json", Json{{"profiles", Json::array({Json{{"name", "packed"}, {"pull_fraction", bad}}})}});
    CHECK_THROWS_AS(loadNoiseProfiles(dir / "c.json"), ConfigError);
    CHECK_THROWS_WITH(loadNoiseProfiles(dir / "c.json"), Catch::Contains("c.json") && Catch::Contains("packed") &&
                                                             Catch::Contains("pull_fraction"));
  }
  writeJsonFileAtomic(dir / "d.json", Json{{"profiles", Json::array({Json{{"name", "packed"}, {"pull_fraction", 1.0}}})}});
  CHECK(loadNoiseProfiles(dir / "d.json").at(0).pull_fraction == 1.f);
}

TEST_CASE("shelf rooms are selected by type", "[synth][front]") {
  CHECK(roomTypeMatches("Shelf", "shelf"));
  CHECK_FALSE(roomTypeMatches("Bedroom", "shelf"));
}

// The same invariants on the real Sweet Home 3D models: the CAD folder
// $VOXSCENE_SYNTH_CHECK_CAD (not $VOXSCENE_CAD: the suite points that at the tiny fixture),
// else data/cad (what `voxscene demo` and scripts/setup.sh make), 6 scenes a room type
// or $VOXSCENE_SYNTH_CHECK_COUNT. Tagged [.slow]: it runs only when asked for, and then
// a missing folder fails (with the command that makes it) rather than passing unseen.
TEST_CASE("synth on the real CAD folder keeps the invariants", "[synth][.slow]") {
  const char* env = std::getenv("VOXSCENE_SYNTH_CHECK_CAD");
  const fs::path cad = env && *env ? fs::path(env) : fs::path(VOXSCENE_SOURCE_DIR) / "data" / "cad";
  if (!fs::exists(cad / "model_info.json"))
    FAIL("no CAD folder at " << cad.string() << " (no model_info.json): make it with `build/voxscene assets "
         "import-sh3d --out " << cad.string() << "` (about 6 s; needs the Debian package sweethome3d-furniture), "
         "or point VOXSCENE_SYNTH_CHECK_CAD at one");
  for (const char* rt : {"bedroom", "livingroom", "diningroom", "shelf"}) {
    ScratchDir scratch(std::string("synth_real_") + rt);
    const fs::path& out = scratch.path;
    const char* n = std::getenv("VOXSCENE_SYNTH_CHECK_COUNT");  // more scenes on demand
    auto o = options(rt, out, n && *n ? std::max(1, std::atoi(n)) : 6);
    o.future = cad;
    const SynthResult r = runSynth(o);
    const auto scenes = readAll(out, rt, r);
    for (const auto& s : scenes) {
      checkInsideFloor(s);
      if (std::string(rt) == "shelf") checkVoxels(s, "shelf_cpu.json", true);
      else checkMeshesApart(s);
    }
  }
}

TEST_CASE("voxscene synth on the command line", "[synth][cli]") {
  ScratchDir scratch("synth_cli");
  const fs::path& out = scratch.path;
  const CliResult run = runVoxscene("synth --room-type bedroom --count 3 --seed 5 --future " + tinyCad().string() +
                                    " --out " + out.string() + " --ascii 1 --threads 1");
  const std::string& text = run.output;
  const int rc = run.code;
  INFO(text);
  CHECK(rc == 0);
  const Json result = lastJsonLine(run);
  CHECK(result.at("scenes") == 3);
  CHECK(result.at("stats").contains("beds_against_wall_share"));
  CHECK(fs::exists(out / "splits.json"));
  CHECK(readAnchors(out / "anchors" / "heavy.json").size() == 3);
  CHECK(readAnchors(out / "anchors" / "crowd.json").size() == 3);
  // A room type the tool does not make is refused by the flag check.
  const std::string bad = std::string(VOXSCENE_BINARY) + " synth --room-type garage --count 1 --future " +
                          tinyCad().string() + " --out " + out.string() + " >/dev/null 2>&1";
  CHECK(std::system(bad.c_str()) != 0);
}
