// CAD retrieval: unit shapes, exact distance transforms, the Soft Chamfer Score (both
// distance paths), the anisotropy threshold, style clustering, the asset index file.
#include <catch2/catch.hpp>

#include <fstream>
#include <random>

#include <unistd.h>

#include "test_cli_run.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/future_db.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/result_retrieval.h"
#include "voxscene/retrieve/retriever.h"
#include "voxscene/retrieve/soft_chamfer.h"
#include "voxscene/voxel/voxelize_job.h"
#include "voxscene/voxel/voxelizer.h"
#include "voxscene/io/json_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

constexpr int kK = 16;  // small K_A keeps the tests fast

Mesh boxesMesh(const std::vector<std::pair<glm::vec3, glm::vec3>>& parts) {
  Mesh m;
  for (const auto& p : parts) m.append(testmesh::box(p.first, p.second));
  return m;
}
// 1 x 0.75 x 0.6 m table: a top and four legs.
Mesh tableMesh() {
  return boxesMesh({{{0, 0.7f, 0}, {1, 0.75f, 0.6f}},
                    {{0, 0, 0}, {0.06f, 0.7f, 0.06f}},
                    {{0.94f, 0, 0}, {1, 0.7f, 0.06f}},
                    {{0, 0, 0.54f}, {0.06f, 0.7f, 0.6f}},
                    {{0.94f, 0, 0.54f}, {1, 0.7f, 0.6f}}});
}
// 0.5 x 0.9 x 0.5 m chair: seat, backrest at -Z, front legs.
Mesh chairMesh() {
  return boxesMesh({{{0, 0.42f, 0}, {0.5f, 0.47f, 0.5f}},
                    {{0, 0.47f, 0}, {0.5f, 0.9f, 0.06f}},
                    {{0, 0, 0}, {0.05f, 0.42f, 0.06f}},
                    {{0.45f, 0, 0}, {0.5f, 0.42f, 0.06f}},
                    {{0, 0, 0.44f}, {0.05f, 0.42f, 0.5f}},
                    {{0.45f, 0, 0.44f}, {0.5f, 0.42f, 0.5f}}});
}

IndexedAsset makeAsset(const std::string& id, const Mesh& m, const std::string& cls) {
  IndexedAsset a;
  a.model_id = id;
  a.category = cls;
  a.classes["bedroom"] = cls;
  Aabb b;
  a.shape = voxelizeUnitShape(m, kK, VoxelizeOptions{}, &b);
  a.centre = b.centre();
  a.half_size = 0.5f * b.extent();
  return a;
}

RetrieveConfig testConfig() {
  RetrieveConfig c;
  c.asset_resolution = kK;
  return c;
}

UnitShape randomShape(int k, double p, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution occ(p);
  std::vector<std::uint8_t> o(static_cast<std::size_t>(k) * k * k);
  for (auto& v : o) v = occ(rng);
  return UnitShape::fromOccupancy(o, k);
}

}  // namespace

TEST_CASE("exact distance transform matches brute force", "[retrieve]") {
  const int n = 7;
  const UnitShape s = randomShape(n, 0.03, 11);
  REQUIRE(!s.empty());
  for (int i = 0; i < n * n * n; ++i) {
    const glm::ivec3 c(i % n, (i / n) % n, i / (n * n));
    int best = 1 << 30;
    for (std::uint32_t p : s.points) {
      const glm::ivec3 q(p % n, (p / n) % n, p / (n * n));
      const glm::ivec3 d = c - q;
      best = std::min(best, d.x * d.x + d.y * d.y + d.z * d.z);
    }
    REQUIRE(s.sq_dist[i] == best);
  }
  const UnitShape none = UnitShape::fromOccupancy(std::vector<std::uint8_t>(27, 0), 3);
  CHECK(none.empty());
  CHECK(none.sq_dist[13] == UnitShape::kNoSite);
}

TEST_CASE("a query equal to an asset retrieves it with S = 1", "[retrieve]") {
  const AssetIndex index =
      AssetIndex::fromAssets({makeAsset("table", tableMesh(), "table"), makeAsset("chair", chairMesh(), "table")}, kK);
  RetrieveConfig cfg = testConfig();
  cfg.anisotropy_threshold = 100.f;  // keep both candidates
  const Retriever r(index, "bedroom", cfg);
  const IndexedAsset& table = index.assets()[0];
  const auto ranked = r.rank(table.shape, "table", table.half_size);
  REQUIRE(ranked.size() == 2);
  CHECK(index.assets()[ranked[0].asset].model_id == "table");
  CHECK(ranked[0].score == 1.0);
  CHECK(ranked[1].score < 0.9);
  CHECK(r.candidates("sofa").empty());
}

TEST_CASE("a placed, rotated, voxelised chair retrieves its model and the matrix maps its box", "[retrieve]") {
  const AssetIndex index = AssetIndex::fromAssets(
      {makeAsset("table", tableMesh(), "chair"), makeAsset("chair", chairMesh(), "chair"),
       makeAsset("cube", testmesh::box({0, 0, 0}, {0.5f, 0.9f, 0.5f}), "chair")},
      kK);
  const IndexedAsset& chair = index.assets()[1];
  Box box;
  box.position = {1.f, 0.45f, 1.2f};
  box.size = chair.half_size * glm::vec3(1.1f, 1.f, 0.95f);
  box.angle = 0.7f;
  const glm::mat4 m = placementMatrix(chair, box);
  // The model's bounding box corners land on the box's corners.
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 s((i & 1) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 4) ? 1.f : -1.f);
    const glm::vec3 raw = chair.centre + s * chair.half_size;
    const glm::vec3 world = glm::vec3(m * glm::vec4(raw, 1.f));
    const glm::vec3 want = box.toWorld(s * box.size);
    CHECK(glm::length(world - want) < 1e-5f);
  }
  // Voxelise the placed chair into a room grid and retrieve it from its voxels.
  Mesh placed = chairMesh();
  placed.transform(m);
  Lattice lat;
  lat.voxel_size = 0.02f;
  const OccupancyGrid occ = voxelizeMesh(placed, lat);
  InstanceGrid grid(lat, occ.lo, occ.dims);
  REQUIRE(grid.writeExclusive(occ, 1, 0) > 0);
  const UnitShape q = queryShapeFromGrid(grid, 1, box, kK);
  REQUIRE(!q.empty());
  const Retriever r(index, "bedroom", testConfig());
  RetrievalObject o{"chair", box, q};
  const auto placements = r.retrieve({o}, RetrieveOptions{});
  REQUIRE(placements.size() == 1);
  CHECK(index.assets()[placements[0].asset].model_id == "chair");
  CHECK(placements[0].score > 0.8);
  CHECK(placements[0].score > placements[0].top[1].score);
}

TEST_CASE("the anisotropy threshold removes stretched candidates, fallback to the least distorted", "[retrieve]") {
  CHECK(anisotropy({1, 1, 1}, {2, 2, 2}) == Approx(1.f));
  CHECK(anisotropy({2, 1, 1}, {1, 1, 1}) == Approx(2.f));
  const AssetIndex index =
      AssetIndex::fromAssets({makeAsset("cube", testmesh::box({0, 0, 0}, {1, 1, 1}), "cabinet"),
                              makeAsset("long", testmesh::box({0, 0, 0}, {2, 1, 1}), "cabinet")},
                             kK);
  const Retriever r(index, "bedroom", testConfig());  // t_a = 1.5
  const UnitShape& q = index.assets()[0].shape;       // both are full boxes in unit space
  bool fallback = true;
  auto ranked = r.rank(q, "cabinet", {0.5f, 0.5f, 0.5f}, DistanceBackend::kDistanceTransform, &fallback);
  REQUIRE(ranked.size() == 1);
  CHECK(index.assets()[ranked[0].asset].model_id == "cube");
  CHECK(!fallback);
  ranked = r.rank(q, "cabinet", {1.1f, 0.5f, 0.5f}, DistanceBackend::kDistanceTransform, &fallback);
  REQUIRE(ranked.size() == 1);
  CHECK(index.assets()[ranked[0].asset].model_id == "long");
  // Nothing within 1.5: the least distorted one, flagged.
  ranked = r.rank(q, "cabinet", {3.f, 0.5f, 0.5f}, DistanceBackend::kDistanceTransform, &fallback);
  REQUIRE(ranked.size() == 1);
  CHECK(index.assets()[ranked[0].asset].model_id == "long");
  CHECK(fallback);
}

TEST_CASE("style clustering joins two identical chairs and keeps a different one apart", "[retrieve]") {
  const AssetIndex index = AssetIndex::fromAssets(
      {makeAsset("chair", chairMesh(), "chair"), makeAsset("stool", testmesh::box({0, 0, 0}, {0.5f, 0.45f, 0.5f}), "chair")},
      kK);
  const Retriever r(index, "bedroom", testConfig());
  const UnitShape chair = index.assets()[0].shape;
  // A chair with a thicker seat: the same model fits best, still similar.
  const UnitShape chair2 = voxelizeUnitShape(
      boxesMesh({{{0, 0.38f, 0}, {0.5f, 0.47f, 0.5f}}, {{0, 0.47f, 0}, {0.5f, 0.9f, 0.06f}},
                 {{0, 0, 0}, {0.05f, 0.42f, 0.06f}}, {{0.45f, 0, 0}, {0.5f, 0.42f, 0.06f}},
                 {{0, 0, 0.44f}, {0.05f, 0.42f, 0.5f}}, {{0.45f, 0, 0.44f}, {0.5f, 0.42f, 0.5f}}}),
      kK, VoxelizeOptions{});
  const glm::vec3 half(0.25f, 0.45f, 0.25f);
  Box b1, b2, b3, b4;
  b1.size = b2.size = b4.size = half;
  b3.size = {0.25f, 0.225f, 0.25f};
  b2.position = {1, 0, 0};
  b4.size = half * glm::vec3(1.3f, 1.f, 1.f);  // same shape, much wider: not the same style
  std::vector<RetrievalObject> objs = {{"chair", b1, chair},
                                       {"chair", b2, chair2},
                                       {"chair", b3, index.assets()[1].shape},
                                       {"chair", b4, chair}};
  const std::vector<int> comp = r.styleComponents(objs);
  CHECK(comp == std::vector<int>{0, 0, 2, 3});
  const auto with = r.retrieve(objs, RetrieveOptions{});
  CHECK(with[0].asset == 0);
  CHECK(with[1].asset == with[0].asset);
  CHECK(with[1].cluster == 0);
  CHECK(with[0].score == 1.0);  // the representative: best top-1 score
  CHECK(with[2].asset == 1);
}

TEST_CASE("kd-tree and distance-transform paths give identical scores and rankings", "[retrieve]") {
  const GaussianTable g(1.0f, kK);
  std::vector<UnitShape> shapes;
  for (unsigned s = 0; s < 4; ++s) shapes.push_back(randomShape(kK, 0.01 + 0.02 * s, 100 + s));
  shapes.push_back(makeAsset("t", tableMesh(), "x").shape);
  shapes.push_back(makeAsset("c", chairMesh(), "x").shape);
  std::vector<KdTreeShape> trees;
  for (const auto& s : shapes) trees.emplace_back(s);
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      const double edt = softChamfer(shapes[i], shapes[j], g);
      const double kd = softChamfer(trees[i], trees[j], g);
      REQUIRE(edt == kd);
      if (i == j) REQUIRE(edt == 1.0);
    }
  const AssetIndex index = AssetIndex::fromAssets(
      {makeAsset("table", tableMesh(), "x"), makeAsset("chair", chairMesh(), "x"),
       makeAsset("cube", testmesh::box({0, 0, 0}, {1, 1, 1}), "x")},
      kK);
  RetrieveConfig cfg = testConfig();
  cfg.anisotropy_threshold = 100.f;
  const Retriever r(index, "bedroom", cfg);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const auto a = r.rank(shapes[i], "x", {0.5f, 0.5f, 0.5f}, DistanceBackend::kDistanceTransform);
    const auto b = r.rank(shapes[i], "x", {0.5f, 0.5f, 0.5f}, DistanceBackend::kKdTree);
    REQUIRE(b.size() == 3);
    REQUIRE(a.size() >= std::min<std::size_t>(cfg.top_k, b.size()));
    for (std::size_t k = 0; k < a.size(); ++k) {
      CHECK(a[k].asset == b[k].asset);
      CHECK(a[k].score == b[k].score);
    }
  }
}

TEST_CASE("the pruned top-k equals scoring every candidate, the upper bound holds", "[retrieve]") {
  const GaussianTable g(1.0f, kK);
  std::vector<UnitShape> shapes;
  for (unsigned s = 0; s < 40; ++s) shapes.push_back(randomShape(kK, 0.002 + 0.01 * (s % 7), 300 + s));
  shapes.push_back(makeAsset("t", tableMesh(), "x").shape);
  shapes.push_back(makeAsset("c", chairMesh(), "x").shape);
  shapes.push_back(shapes[3]);  // an exact tie
  std::vector<const UnitShape*> cand;
  for (const auto& s : shapes) cand.push_back(&s);
  for (std::size_t qi : {std::size_t(3), std::size_t(40), std::size_t(41)}) {
    const UnitShape& q = shapes[qi];
    std::vector<ScoredCandidate> all;
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const double sc = softChamfer(q, shapes[i], g);
      CHECK(softChamferUpperBound(q, shapes[i], g) >= sc - 1e-12);
      all.push_back({static_cast<int>(i), sc});
    }
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
    std::size_t scored = 0;
    const auto top = topSoftChamfer(q, cand, 3, g, &scored);
    REQUIRE(top.size() >= 3);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(top[k].candidate == all[k].candidate);
      CHECK(top[k].score == all[k].score);
    }
    CHECK(scored < shapes.size());  // something was pruned
  }
}

TEST_CASE("the asset index round-trips, a stale or missing index is a clear error naming the file", "[retrieve]") {
  ScratchDir tmp("retrieve_index");
  const fs::path cad = tmp.path / "cad";
  fs::create_directories(cad / "bed-1");
  fs::create_directories(cad / "ns-2");
  fs::create_directories(cad / "lamp-3");
  writeObj(cad / "bed-1" / "raw_model.obj", testmesh::box({-1, 0, -1}, {1, 0.5f, 1.1f}));
  writeObj(cad / "ns-2" / "raw_model.obj", tableMesh());
  writeObj(cad / "lamp-3" / "raw_model.obj", testmesh::box({0, 0, 0}, {0.3f, 1.6f, 0.3f}));
  const auto writeInfo = [&](const std::string& extra) {
    std::ofstream(cad / "model_info.json")
        << R"([{"model_id": "bed-1", "category": "King-size Bed"}, {"model_id": "ns-2", "category": "Nightstand"},)"
        << R"( {"model_id": "lamp-3", "category": "no such category"}])" << extra;
  };
  writeInfo("");
  ProjectConfig cfg;
  cfg.retrieve.asset_resolution = kK;
  const FutureDatabase db = FutureDatabase::open(cad);
  AssetIndexBuildReport rep;
  const AssetIndex built = AssetIndex::build(db, cfg, 1, &rep);
  CHECK(rep.indexed == 2);
  CHECK(rep.unclassified == 1);
  const fs::path file = tmp.path / "cad.vsidx";
  built.save(file);

  const AssetIndex loaded = AssetIndex::load(file, cfg);
  REQUIRE(loaded.assets().size() == 2);
  CHECK(loaded.assets()[0].model_id == "bed-1");
  CHECK(assetClass(loaded.assets()[0], "bedroom") == "double_bed");
  CHECK(assetClass(loaded.assets()[1], "bedroom") == "nightstand");
  CHECK(loaded.assets()[0].half_size.z == Approx(1.05f));
  CHECK(loaded.assets()[1].shape.sq_dist == built.assets()[1].shape.sq_dist);
  CHECK(loaded.assets()[1].shape.points == built.assets()[1].shape.points);
  CHECK(fs::exists(loaded.assets()[0].obj_path));

  // Another config: stale.
  ProjectConfig other = cfg;
  other.retrieve.asset_resolution = 8;
  CHECK_THROWS_WITH(AssetIndex::load(file, other),
                    Catch::Contains(file.string()) && Catch::Contains("stale") && Catch::Contains("config"));
  other = cfg;
  other.voxel.surface_band = 0.5f;
  CHECK_THROWS_AS(AssetIndex::load(file, other), ConfigError);
  // The CAD folder changed: stale.
  writeInfo("\n");
  CHECK_THROWS_WITH(AssetIndex::load(file, cfg), Catch::Contains(file.string()) && Catch::Contains("changed"));
  // Missing and truncated.
  CHECK_THROWS_WITH(AssetIndex::load(tmp.path / "nope.vsidx", cfg), Catch::Contains("nope.vsidx"));
  CHECK_THROWS_AS(AssetIndex::load(tmp.path / "nope.vsidx", cfg), IoError);
  std::ofstream(tmp.path / "bad.vsidx") << "VOXSIDX1";
  CHECK_THROWS_AS(AssetIndex::load(tmp.path / "bad.vsidx", cfg), FormatError);
}

namespace {
int runCli(const std::string& args, std::string* output) {
  CliResult r = runVoxscene(args);
  *output = std::move(r.output);
  return r.code;
}
// The tiny 3D-FRONT fixture voxelized into `dir`/rooms, turned into ground-truth result
// folders in `dir`/res, and its CAD folder indexed into `dir`/tiny.vsidx.
struct TinyResults {
  VoxelizeJobOptions vj;
  fs::path results, index;
  std::string config = std::string(VOXSCENE_SOURCE_DIR) + "/configs/room_cpu.json";
};

TinyResults tinyResults(const fs::path& dir) {
  TinyResults t;
  const std::string data = VOXSCENE_TEST_DATA;
  t.vj.front = data + "/front_tiny/house.json";
  t.vj.future = data + "/front_tiny/future";
  t.vj.out = dir / "rooms";
  t.vj.threads = 1;
  REQUIRE(runVoxelizeJob(t.vj).rooms_written == 1);
  t.results = dir / "res";
  t.index = dir / "tiny.vsidx";
  std::string out;
  REQUIRE(runCli("gt-result --grid " + t.vj.out.string() + " --out " + t.results.string(), &out) == 0);
  REQUIRE(runCli("--config " + t.config + " assets index --future " + t.vj.future.string() + " --out " +
                     t.index.string(),
                 &out) == 0);
  return t;
}
}  // namespace

TEST_CASE("voxelize -> gt-result -> assets index -> retrieve on the tiny 3D-FRONT fixture", "[retrieve][cli]") {
  ScratchDir tmp("retrieve_cli");
  const TinyResults tiny = tinyResults(tmp.path);
  const VoxelizeJobOptions& vj = tiny.vj;
  const std::string& cfg = tiny.config;
  const fs::path& index = tiny.index;
  std::string out;
  // A missing index: a clear error naming the file, non-zero exit.
  CHECK(runCli("retrieve --result " + (tmp.path / "res").string() + " --index " + (tmp.path / "nope.vsidx").string(),
               &out) != 0);
  CHECK(out.find("nope.vsidx") != std::string::npos);
  // The paper's placement first (each model stretched to its box, no settle).
  REQUIRE(runCli("--config " + cfg + " retrieve --no-fit --no-settle --result " + (tmp.path / "res").string() +
                     " --index " + index.string(),
                 &out) == 0);
  CHECK(out.find("\"gt_top1_rate\":1.0") != std::string::npos);

  // A result folder without voxels: the error names layout.vdb.
  const ProjectConfig pc = loadConfig(cfg);
  const AssetIndex idx = AssetIndex::load(index, pc);
  for (const auto& e : fs::directory_iterator(tmp.path / "res")) {
    const fs::path bare = tmp.path / "bare";
    fs::copy(e.path(), bare, fs::copy_options::recursive);
    fs::remove(bare / "layout.vdb");
    CHECK_THROWS_WITH(retrieveResultFolder(bare, idx, pc, RetrieveOptions{}), Catch::Contains("layout.vdb"));
    // The size baseline needs no voxels.
    CHECK(retrieveResultFolder(bare, idx, pc, RetrieveOptions{RetrievalMethod::kSize}).retrieved >= 2);
    break;
  }

  // Every placed object has its GT model, and the matrix puts its raw bounds on the GT box.
  const FutureDatabase db = FutureDatabase::open(vj.future);
  std::size_t checked = 0;
  for (const auto& e : fs::directory_iterator(tmp.path / "res")) {
    const Json j = readJsonFile(e.path() / "objects.json");
    for (const auto& o : j["objects"]) {
      if (o["status"] != "placed") continue;
      CHECK(o["asset"]["model_id"] == o["gt_model_id"]);
      glm::mat4 m(1.f);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m[c][r] = o["matrix"][r][c].get<float>();
      Box box;
      box.position = requireVec3(o["box"]["position"], "");
      box.size = requireVec3(o["box"]["size"], "");
      box.angle = o["box"]["angle"].get<float>();
      const Aabb raw = db.modelBounds(o["gt_model_id"].get<std::string>());
      for (int i = 0; i < 8; ++i) {
        const glm::vec3 s((i & 1) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 4) ? 1.f : -1.f);
        const glm::vec3 p = glm::vec3(m * glm::vec4(raw.centre() + 0.5f * s * raw.extent(), 1.f));
        CHECK(glm::length(p - box.toWorld(s * box.size)) < 1e-4f);
      }
      ++checked;
    }
  }
  CHECK(checked >= 2);

  // Fitted to the voxels and settled (the default): the same models, each fitted box
  // within half a voxel of the true box, each settle within its bound.
  REQUIRE(runCli("--config " + cfg + " retrieve --result " + (tmp.path / "res").string() + " --index " +
                     index.string(),
                 &out) == 0);
  CHECK(out.find("\"gt_top1_rate\":1.0") != std::string::npos);
  for (const auto& e : fs::directory_iterator(tmp.path / "res")) {
    const Json j = readJsonFile(e.path() / "objects.json");
    const float s = j["voxel_size"].get<float>();
    for (const auto& o : j["objects"]) {
      if (o["status"] != "placed") continue;
      REQUIRE(o.contains("fit"));
      REQUIRE(o.contains("settle"));
      const glm::vec3 fitted = requireVec3(o["fit"]["box"]["position"], ""), truth = requireVec3(o["box"]["position"], "");
      const glm::vec3 fs_ = requireVec3(o["fit"]["box"]["size"], ""), ts = requireVec3(o["box"]["size"], "");
      for (int a = 0; a < 3; ++a) {
        CHECK(std::abs(fitted[a] - truth[a]) <= 0.5f * s + 1e-4f);
        CHECK(std::abs(fs_[a] - ts[a]) <= 0.5f * s + 1e-4f);
      }
      CHECK(glm::length(requireVec3(o["settle"]["translation"], "")) <= s + 1e-4f);
    }
  }
}

TEST_CASE("a class without models takes a related class's model, none related: rejected, never placed bare",
          "[retrieve][hardening]") {
  const AssetIndex index =
      AssetIndex::fromAssets({makeAsset("chair-1", chairMesh(), "chair"), makeAsset("table-1", tableMesh(), "table")}, kK);
  const Retriever r(index, "bedroom", testConfig());
  CHECK(r.substituteClass("dressing_chair", glm::vec3(0.25f, 0.45f, 0.25f)) == "chair");
  CHECK(r.substituteClass("wardrobe", glm::vec3(0.5f)).empty());
  RetrievalObject chair, wardrobe;
  chair.category = "dressing_chair";
  chair.box.size = glm::vec3(0.25f, 0.45f, 0.25f);
  wardrobe.category = "wardrobe";
  wardrobe.box.size = glm::vec3(0.5f, 1.f, 0.3f);
  RetrieveOptions opt;
  opt.method = RetrievalMethod::kSize;
  const std::vector<Placement> p = r.retrieve({chair, wardrobe}, opt);
  REQUIRE(p.size() == 2);
  CHECK(p[0].asset == 0);
  CHECK(p[0].model_class == "chair");
  CHECK(p[1].asset == -1);
}

TEST_CASE("retrieve over many folders finishes the good ones and reports the bad ones, which stay as they were",
          "[retrieve][cli][hardening]") {
  ScratchDir tmp("retrieve_batch");
  const TinyResults tiny = tinyResults(tmp.path);
  const std::string& cfg = tiny.config;
  const fs::path& index = tiny.index;
  std::string out;
  // Two copies of the room: "a" broken (it sorts first), "b" good.
  const fs::path room = fs::directory_iterator(tmp.path / "res")->path();
  const fs::path batch = tmp.path / "batch";
  fs::create_directories(batch);
  fs::copy(room, batch / "a", fs::copy_options::recursive);
  fs::copy(room, batch / "b", fs::copy_options::recursive);
  std::ofstream(batch / "a" / "objects.json", std::ios::app) << "}";
  const std::string a_before = readFileBytes(batch / "a" / "objects.json");
  const int code = runCli("--config " + cfg + " retrieve --result " + batch.string() + " --index " + index.string(), &out);
  INFO(out);
  CHECK(code == 1);
  CHECK(out.find((batch / "a").string()) != std::string::npos);
  CHECK(readFileBytes(batch / "a" / "objects.json") == a_before);
  const Json b = readJsonFile(batch / "b" / "objects.json");
  int with_asset = 0;
  for (const auto& o : b["objects"]) with_asset += o.contains("asset");
  CHECK(with_asset >= 2);

  // The index carries a checksum: flipped bytes are refused, naming the file.
  std::string bytes = readFileBytes(index);
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 4096 && i < bytes.size(); ++i) bytes[i] ^= 0x21;
  std::ofstream(index, std::ios::binary | std::ios::trunc) << bytes;
  CHECK_THROWS_WITH(AssetIndex::load(index, loadConfig(cfg)), Catch::Contains("tiny.vsidx") && Catch::Contains("SHA-256"));
}
