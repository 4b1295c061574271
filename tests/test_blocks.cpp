#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>


#include "test_block_fixture.h"
#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/blocks_job.h"
#include "voxscene/blocks/local_block.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/scene_splits.h"
#include "voxscene/voxel/vdb_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

using block_fixture::kS;
const std::vector<std::string> kClasses = {"double_bed", "nightstand", "structure"};

InstanceGrid emptyGrid() {
  Lattice lat;
  lat.voxel_size = kS;
  InstanceGrid g(lat, glm::ivec3(0), glm::ivec3(40));
  g.class_names = kClasses;
  return g;
}

using block_fixture::boxOf;
using block_fixture::fill;

// A room folder of `voxscene voxelize` by hand: grid.vdb + objects.json.
void writeRoom(const fs::path& dir, const std::string& id, const InstanceGrid& g, const std::vector<Box>& boxes) {
  fs::create_directories(dir);
  writeInstanceGridVdb(dir / "grid.vdb", g);
  Json objs = Json::array();
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    objs.push_back({{"index", i},
                    {"instance", i + 1},
                    {"category", b.category},
                    {"box",
                     {{"position", {b.position.x, b.position.y, b.position.z}},
                      {"size", {b.size.x, b.size.y, b.size.z}},
                      {"angle", b.angle}}},
                    {"voxels", g.count(static_cast<std::int32_t>(i + 1))}});
  }
  writeJsonFileAtomic(dir / "objects.json",
                      {{"scene_id", id}, {"class_names", g.class_names}, {"objects", objs}});
}

// g rotated by quarter turns q about +Y around the lattice point (cx, cz): voxel
// centre offset (u, w) -> yawMatrix: (cos u + sin w, -sin u + cos w).
InstanceGrid rotated(const InstanceGrid& g, int q, int cx, int cz) {
  InstanceGrid out = emptyGrid();
  const int c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
  const int co = c[((q % 4) + 4) % 4], si = s[((q % 4) + 4) % 4];
  for (int z = 0; z < 40; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        const std::int32_t id = g.id({x, y, z});
        if (id == 0) continue;
        const double u = x + 0.5 - cx, w = z + 0.5 - cz;
        const double u2 = co * u + si * w, w2 = -si * u + co * w;
        out.set({static_cast<int>(std::floor(u2 + cx)), y, static_cast<int>(std::floor(w2 + cz))}, id,
                g.cls({x, y, z}));
      }
  return out;
}


}  // namespace

TEST_CASE("a yaw-0 box lands centred in the block with exact counts", "[blocks]") {
  InstanceGrid g = emptyGrid();
  fill(g, {10, 10, 10}, {16, 14, 18}, 1, 0);  // 6 x 4 x 8 voxels, centre on a lattice corner
  LocalBlockOptions opt;
  opt.size = 16;
  const LocalBlock b = extractLocalBlock(g, boxOf({10, 10, 10}, {16, 14, 18}), 0, opt);
  REQUIRE(b.size == 16);
  CHECK(b.target_instance == 1);
  CHECK(b.count(kBlockTarget) == 6 * 4 * 8);
  CHECK(b.count(kBlockContext) == 0);
  CHECK(b.count(kBlockFree) == 16 * 16 * 16 - 192);
  // Centred: target voxels a in [5, 11), b in [6, 10), c in [4, 12).
  for (int c = 0; c < 16; ++c)
    for (int y = 0; y < 16; ++y)
      for (int a = 0; a < 16; ++a) {
        const bool in = a >= 5 && a < 11 && y >= 6 && y < 10 && c >= 4 && c < 12;
        const std::size_t i = b.offset(a, y, c);
        REQUIRE(b.state[i] == (in ? kBlockTarget : kBlockFree));
        REQUIRE(b.cls[i] == (in ? 0 : -1));
        REQUIRE(b.instance[i] == (in ? 1 : 0));
      }
}

TEST_CASE("a box turned by 90 degrees gives the unrotated block exactly", "[blocks]") {
  InstanceGrid g0 = emptyGrid();
  fill(g0, {10, 10, 10}, {16, 14, 18}, 1, 0);
  fill(g0, {18, 10, 12}, {20, 12, 14}, 2, 1);  // a nightstand beside it (+x)
  // Rotated by +90 deg about +Y: canonical (x, z) -> room (z, -x) about the centre (13, 14).
  InstanceGrid g90 = emptyGrid();
  fill(g90, {9, 10, 11}, {17, 14, 17}, 1, 0);
  fill(g90, {11, 10, 7}, {13, 12, 9}, 2, 1);  // the nightstand turned with it
  Box b0 = boxOf({10, 10, 10}, {16, 14, 18});
  Box b90 = b0;
  b90.angle = static_cast<float>(M_PI / 2);
  LocalBlockOptions opt;
  opt.size = 16;
  const LocalBlock a = extractLocalBlock(g0, b0, 0, opt);
  const LocalBlock r = extractLocalBlock(g90, b90, 0, opt);
  CHECK(a.count(kBlockTarget) == 192);
  CHECK(a.count(kBlockContext) > 0);
  CHECK(r.state == a.state);
  CHECK(r.cls == a.cls);
  CHECK(r.instance == a.instance);
  CHECK(r.sdf_sq == a.sdf_sq);
}

TEST_CASE("every quarter turn gives the canonical block exactly, a shift moves the block", "[blocks]") {
  InstanceGrid g0 = emptyGrid();
  fill(g0, {10, 10, 10}, {16, 14, 18}, 1, 0);
  fill(g0, {18, 10, 12}, {20, 12, 14}, 2, 1);
  fill(g0, {10, 9, 10}, {16, 10, 18}, -1, 2);
  const Box b0 = boxOf({10, 10, 10}, {16, 14, 18});
  LocalBlockOptions opt;
  opt.size = 16;
  const LocalBlock a = extractLocalBlock(g0, b0, 0, opt);
  for (int q : {1, 2, 3, -1, -2}) {
    const InstanceGrid g = rotated(g0, q, 13, 14);
    REQUIRE(g.count(1) == 192);
    Box b = b0;
    b.angle = wrapAngle(static_cast<float>(q * M_PI / 2));
    const LocalBlock r = extractLocalBlock(g, b, 0, opt);
    INFO("quarter turns " << q);
    CHECK(r.state == a.state);
    CHECK(r.cls == a.cls);
    CHECK(r.instance == a.instance);
    CHECK(r.sdf_sq == a.sdf_sq);
  }
  // δ_l = (1, 0, -2): block voxel (a, b, c) of the shifted block is (a+1, b, c-2) of the canonical one.
  opt.shift = {1, 0, -2};
  const LocalBlock s = extractLocalBlock(g0, b0, 0, opt);
  for (int c = 2; c < 16; ++c)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 15; ++x) REQUIRE(s.instance[s.offset(x, y, c)] == a.instance[a.offset(x + 1, y, c - 2)]);
}

TEST_CASE("context objects and structure are state 1 with their class, outside the grid is structure", "[blocks]") {
  InstanceGrid g = emptyGrid();
  fill(g, {2, 0, 2}, {6, 4, 6}, 1, 0);              // target in the corner
  fill(g, {6, 0, 2}, {8, 4, 6}, 2, 1);              // other object
  fill(g, {0, 0, 0}, {40, 1, 40}, -1, 2);           // floor (structure)
  fill(g, {2, 0, 2}, {6, 4, 6}, 1, 0);
  LocalBlockOptions opt;
  opt.size = 16;
  const LocalBlock b = extractLocalBlock(g, boxOf({2, 0, 2}, {6, 4, 6}), 0, opt);
  // Block voxel a samples lattice x = a - 4 (centre 4, K/2 = 8), y = b - 6, z = c - 4.
  auto at = [&](int x, int y, int z) { return b.offset(x + 4, y + 6, z + 4); };
  CHECK(b.state[at(3, 2, 3)] == kBlockTarget);
  CHECK(b.state[at(7, 2, 3)] == kBlockContext);
  CHECK(b.cls[at(7, 2, 3)] == 1);
  CHECK(b.instance[at(7, 2, 3)] == 2);
  CHECK(b.state[at(10, 0, 10)] == kBlockContext);  // floor
  CHECK(b.instance[at(10, 0, 10)] == -1);
  CHECK(b.cls[at(10, 0, 10)] == 2);
  CHECK(b.state[at(-1, 3, 3)] == kBlockContext);  // outside the grid: structure
  CHECK(b.instance[at(-1, 3, 3)] == -1);
  CHECK(b.cls[at(-1, 3, 3)] == 2);
  CHECK(b.state[at(10, 3, 10)] == kBlockFree);
  CHECK(b.cls[at(10, 3, 10)] == -1);
  CHECK(b.count(kBlockTarget) == 4 * 4 * 4);
}

TEST_CASE("the target SDF of a cube: exact values and truncation", "[blocks]") {
  const int k = 16;
  std::vector<std::uint8_t> state(k * k * k, kBlockFree);
  auto off = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * k + y) * k + x; };
  for (int z = 6; z < 10; ++z)
    for (int y = 6; y < 10; ++y)
      for (int x = 6; x < 10; ++x) state[off(x, y, z)] = kBlockTarget;
  state[off(0, 0, 0)] = kBlockContext;  // context does not count as target
  const auto d = targetSignedSquaredDistance(state, k, 4);
  CHECK(d[off(10, 7, 7)] == 1);    // next to a face
  CHECK(d[off(5, 7, 7)] == 1);
  CHECK(d[off(10, 10, 7)] == 2);   // next to an edge
  CHECK(d[off(10, 10, 10)] == 3);  // next to a corner
  CHECK(d[off(12, 7, 7)] == 9);    // 3 voxels out
  CHECK(d[off(6, 7, 7)] == -1);    // boundary layer
  CHECK(d[off(7, 7, 7)] == -4);    // the 2^3 core: 2 voxels from the outside
  CHECK(d[off(0, 0, 0)] == 16);    // truncated at T^2
  LocalBlock b;
  b.sdf_sq = d;
  CHECK(b.sdf(off(12, 7, 7)) == 3.f);
  CHECK(b.sdf(off(7, 7, 7)) == -2.f);
  CHECK(b.sdf(off(10, 10, 7)) == Approx(std::sqrt(2.f)));
  CHECK(b.sdf(off(0, 0, 0)) == 4.f);
  for (std::size_t i = 0; i < d.size(); ++i) {
    REQUIRE((state[i] == kBlockTarget) == (d[i] < 0));
    REQUIRE(std::abs(static_cast<int>(d[i])) <= 16);
  }
  const auto t2 = targetSignedSquaredDistance(state, k, 2);
  CHECK(t2[off(12, 7, 7)] == 4);
  CHECK(t2[off(7, 7, 7)] == -4);
  CHECK(t2[off(10, 7, 7)] == 1);
  // No target: everything at +T^2.
  const auto none = targetSignedSquaredDistance(std::vector<std::uint8_t>(k * k * k, kBlockFree), k, 3);
  CHECK(std::all_of(none.begin(), none.end(), [](std::int8_t v) { return v == 9; }));
}

TEST_CASE("block records round-trip bit-exactly and reject corruption", "[blocks][io]") {
  InstanceGrid g = emptyGrid();
  fill(g, {0, 0, 0}, {40, 1, 40}, -1, 2);
  fill(g, {10, 1, 10}, {16, 5, 18}, 1, 0);
  fill(g, {16, 1, 10}, {19, 4, 13}, 2, 1);
  LocalBlockOptions opt;
  opt.size = 32;
  const LocalBlock b = extractLocalBlock(g, boxOf({10, 1, 10}, {16, 5, 18}), 0, opt);
  const std::string rec = encodeBlock(b);
  CHECK(rec.size() < 32 * 32 * 32 / 4);  // run-length coded
  const LocalBlock d = decodeBlock(rec.data(), rec.size(), "mem");
  CHECK(d.size == b.size);
  CHECK(d.target_instance == b.target_instance);
  CHECK(d.state == b.state);
  CHECK(d.cls == b.cls);
  CHECK(d.instance == b.instance);
  CHECK(d.sdf_sq == b.sdf_sq);
  std::string bad = rec;
  bad[bad.size() / 2] ^= 0x5A;
  CHECK_THROWS_AS(decodeBlock(bad.data(), bad.size(), "mem"), FormatError);
  CHECK_THROWS_WITH(decodeBlock(rec.data(), rec.size() - 3, "shard-x.vxb @0"), Catch::Contains("shard-x.vxb"));
}

TEST_CASE("runBlocksJob writes shards and an index the dataset reads back, resume keeps shards", "[blocks][io]") {
  ScratchDir scratch("blocks_job");
  const fs::path& root = scratch.path;
  const fs::path rooms = root / "rooms", out = root / "out";
  std::vector<InstanceGrid> grids;
  std::vector<std::vector<Box>> boxes;
  for (int r = 0; r < 3; ++r) {
    InstanceGrid g = emptyGrid();
    fill(g, {0, 0, 0}, {40, 1, 40}, -1, 2);
    fill(g, {10 + r, 1, 10}, {16 + r, 5, 18}, 1, 0);
    fill(g, {20, 1, 20}, {23, 4, 22}, 2, 1);
    Box a = boxOf({10 + r, 1, 10}, {16 + r, 5, 18});
    Box n = boxOf({20, 1, 20}, {23, 4, 22});
    n.category = "nightstand";
    n.angle = r == 2 ? static_cast<float>(M_PI / 2) : 0.f;
    writeRoom(rooms / ("room" + std::to_string(r)), "scene" + std::to_string(r), g, {a, n});
    grids.push_back(std::move(g));
    boxes.push_back({a, n});
  }
  writeJsonFileAtomic(root / "splits.json", {{"train", {"scene0", "scene1"}}, {"val", {"scene2"}}, {"test", Json::array()}});
  BlocksJobOptions opt;
  opt.rooms = rooms;
  opt.out = out;
  opt.split_files = {root / "splits.json"};
  opt.config.block.size = 16;
  opt.config.voxel.voxel_size = kS;
  opt.blocks_per_shard = 3;  // room0+room1 -> shard 0 (4 blocks), room2 -> shard 1
  const BlocksJobResult r = runBlocksJob(opt);
  CHECK(r.blocks == 6);
  CHECK(r.shards == 2);
  CHECK(r.shards_written == 2);
  CHECK(fs::exists(out / "shard-00000.vxb"));
  CHECK(fs::exists(out / "shard-00001.vxb"));

  const BlockDataset ds = BlockDataset::open(out);
  REQUIRE(ds.size() == 6);
  CHECK(ds.config().size == 16);
  CHECK(ds.config().sdf_truncation == 4);
  CHECK(ds.indicesOfSplit("val") == std::vector<std::size_t>{4, 5});
  LocalBlockOptions lopt;
  lopt.size = 16;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const BlockRecord& rec = ds.record(i);
    const int room = static_cast<int>(i / 2);
    CHECK(rec.scene_id == "scene" + std::to_string(room));
    CHECK(rec.object == static_cast<int>(i % 2));
    CHECK(rec.cls == static_cast<int>(i % 2));
    CHECK(rec.shard == (room < 2 ? 0 : 1));
    const LocalBlock want = extractLocalBlock(grids[room], boxes[room][i % 2], rec.object, lopt);
    const LocalBlock got = ds.read(i);
    REQUIRE(got.state == want.state);
    REQUIRE(got.cls == want.cls);
    REQUIRE(got.instance == want.instance);
    REQUIRE(got.sdf_sq == want.sdf_sq);
  }

  // Resume: both shards kept, no room read.
  const BlocksJobResult again = runBlocksJob(opt);
  CHECK(again.shards_kept == 2);
  CHECK(again.rooms_read == 0);
  CHECK(again.blocks == 6);
  // A changed block config redoes them.
  opt.config.block.sdf_truncation = 3;
  const BlocksJobResult changed = runBlocksJob(opt);
  CHECK(changed.shards_written == 2);
  CHECK(BlockDataset::open(out).config().sdf_truncation == 3);
  CHECK(changed.blocks_clipped == 0);
  // Fewer rooms: the plan has one shard; the second is removed.
  fs::remove_all(rooms / "room2");
  const BlocksJobResult fewer = runBlocksJob(opt);
  CHECK(fewer.shards == 1);
  CHECK(fewer.shards_kept == 1);
  CHECK(BlockDataset::open(out).size() == 4);
  CHECK_FALSE(fs::exists(out / "shard-00001.vxb"));
}

TEST_CASE("blocks: bad input gives errors naming the file", "[blocks][io]") {
  ScratchDir scratch("blocks_bad");
  const fs::path& root = scratch.path;
  InstanceGrid g = emptyGrid();
  fill(g, {10, 1, 10}, {16, 5, 18}, 1, 0);
  writeRoom(root / "rooms" / "a", "a", g, {boxOf({10, 1, 10}, {16, 5, 18})});

  const RoomBlockSource src = readRoomBlockSource(root / "rooms" / "a");
  CHECK_THROWS_WITH(extractObjectBlock(src, 1, {}), Catch::Contains("objects.json") && Catch::Contains("out of range"));
  CHECK_THROWS_AS(extractLocalBlock(g, boxOf({0, 0, 0}, {1, 1, 1}), -1, {}), FormatError);
  LocalBlockOptions bad_t;
  bad_t.sdf_truncation = 12;
  CHECK_THROWS_AS(extractLocalBlock(g, boxOf({0, 0, 0}, {1, 1, 1}), 0, bad_t), ConfigError);

  fs::remove(root / "rooms" / "a" / "grid.vdb");
  CHECK_THROWS_WITH(readRoomBlockSource(root / "rooms" / "a"), Catch::Contains("grid.vdb"));
  BlocksJobOptions opt;
  opt.rooms = root / "rooms";
  opt.out = root / "out";
  CHECK_THROWS_WITH(runBlocksJob(opt), Catch::Contains("grid.vdb"));
  CHECK_FALSE(fs::exists(root / "out" / "shard-00000.vxb"));
  CHECK_THROWS_WITH(BlockDataset::open(root / "out"), Catch::Contains("index.json"));
  CHECK_THROWS_WITH(BlockDataset::open(root / "nowhere"), Catch::Contains("index.json"));
}

TEST_CASE("voxscene blocks: CLI smoke, then a clear error for a bad --rooms", "[blocks][cli]") {
  ScratchDir scratch("blocks_cli");
  const fs::path& root = scratch.path;
  InstanceGrid g = emptyGrid();
  fill(g, {0, 0, 0}, {40, 1, 40}, -1, 2);
  fill(g, {10, 1, 10}, {16, 5, 18}, 1, 0);
  writeRoom(root / "rooms" / "a", "a", g, {boxOf({10, 1, 10}, {16, 5, 18})});
  std::ofstream(root / "k16.json") << R"({"voxel": {"voxel_size": 0.1}, "block": {"size": 16}})";
  const CliResult r = runVoxscene("blocks --rooms " + (root / "rooms").string() + " --config " + (root / "k16.json").string() +
                       " --out " + (root / "out").string());
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("\"blocks\":1") && Catch::Contains("bytes_per_block"));
  CHECK(BlockDataset::open(root / "out").size() == 1);
  const CliResult bad = runVoxscene("blocks --rooms " + (root / "nowhere").string() + " --out " + (root / "out2").string());
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("nowhere"));
}

// The K = 32 block of bench/blocks_bench.cpp (which times these steps): what can be
// asserted of them without a clock.
TEST_CASE("blocks at K = 32: extraction, SDF, encode and decode agree", "[blocks][io]") {
  InstanceGrid g = emptyGrid();
  fill(g, {0, 0, 0}, {40, 1, 40}, -1, 2);
  fill(g, {8, 1, 8}, {30, 9, 32}, 1, 0);
  fill(g, {31, 1, 10}, {36, 6, 15}, 2, 1);
  const Box box = boxOf({8, 1, 8}, {30, 9, 32});
  LocalBlockOptions opt;
  opt.size = 32;
  const LocalBlock b = extractLocalBlock(g, box, 0, opt);
  REQUIRE(b.size == 32);
  REQUIRE(b.voxels() == 32u * 32u * 32u);
  CHECK(b.count(kBlockTarget) == 22u * 8u * 24u);  // the whole box fits the 3.2 m block
  CHECK(b.count(kBlockContext) > 0);                // floor and the nightstand
  CHECK(b.sdf_sq == targetSignedSquaredDistance(b.state, 32, 4));
  const LocalBlock again = extractLocalBlock(g, box, 0, opt);
  CHECK(again.state == b.state);
  CHECK(again.sdf_sq == b.sdf_sq);
  const std::string rec = encodeBlock(b);
  CHECK(rec.size() < 2 * 32 * 32 * 32 / 4);  // run-length coded: under a quarter of the raw 2 bytes a voxel
  const LocalBlock d = decodeBlock(rec.data(), rec.size(), "k32");
  CHECK(d.size == 32);
  CHECK(d.state == b.state);
  CHECK(d.cls == b.cls);
  CHECK(d.instance == b.instance);
  CHECK(d.sdf_sq == b.sdf_sq);
  CHECK(encodeBlock(d) == rec);
}

TEST_CASE("splits.json: scene ids by split, one set of checks for blocks and generate", "[blocks]") {
  ScratchDir tmp("scene_splits");
  const fs::path good = tmp.path / "good.json", twice = tmp.path / "twice.json", bad = tmp.path / "bad.json";
  writeJsonFileAtomic(good, Json{{"train", {"a", "b"}}, {"test", {"c"}}});
  const auto split_of = readSceneSplits(good);
  CHECK(split_of == std::map<std::string, std::string>{{"a", "train"}, {"b", "train"}, {"c", "test"}});
  writeJsonFileAtomic(twice, Json{{"train", {"a"}}, {"val", {"a"}}});
  CHECK_THROWS_WITH(readSceneSplits(twice), Catch::Contains("twice.json.val") && Catch::Contains("'a'"));
  writeJsonFileAtomic(bad, Json{{"test", {"c", 3}}});
  CHECK_THROWS_WITH(readSceneSplits(bad), Catch::Contains("bad.json.test") && Catch::Contains("scene id strings"));
}
