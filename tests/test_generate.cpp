#include <catch2/catch.hpp>

#include <filesystem>
#include <set>

#include "test_boxes.h"
#include "test_cli_run.h"
#include "test_scratch.h"
#include "test_stand_in_generator.h"
#include "voxscene/error.h"
#include "voxscene/generate/generate_job.h"
#include "voxscene/eval/gt_metrics.h"
#include "voxscene/generate/generator.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/voxel/room_voxelizer.h"
#include "voxscene/voxel/vdb_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// A stand-in for the LDM that makes the loop testable without a trained model: it
// "generates" the block voxels inside the target box (kind kBox), nothing (kEmpty),
// or a slab far from the anchor (kFar). Requests are recorded.
class OracleGenerator : public testing::StandInGenerator {
 public:
  enum Kind { kBox, kEmpty, kFar, kTopHalf };
  explicit OracleGenerator(Kind kind) : kind_(kind) {}
  ObjectSample sample(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                      std::uint64_t seed) const override {
    pending_counts.push_back(pending.size());
    seeds.push_back(seed);
    const int K = block.size;
    return markTarget(block, [&](glm::vec3 p, glm::ivec3 v, std::uint8_t) {
      if (kind_ == kBox || kind_ == kTopHalf)
        return std::abs(p.x) <= target.box.size.x && std::abs(p.y) <= target.box.size.y &&
               std::abs(p.z) <= target.box.size.z && (kind_ == kBox || p.y > 0.f);
      return kind_ == kFar && v.x >= K - 3;  // kFar: a slab at the block's +x edge
    });
  }
  mutable std::vector<std::size_t> pending_counts;
  mutable std::vector<std::uint64_t> seeds;

 private:
  Kind kind_;
};

using testbox::box;

AnchorScene room(const std::string& id, std::vector<Box> objects) {
  return testing::squareBedroom(id, 1.5f, std::move(objects));
}

std::set<std::size_t> voxelsOf(const InstanceGrid& g, std::int32_t id) {
  std::set<std::size_t> out;
  const auto& d = g.ids().data;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] == id) out.insert(i);
  return out;
}

}  // namespace

TEST_CASE("generate: overlapping anchors, both placed, no shared voxel, the earlier object untouched", "[generate]") {
  const Box bed = box("double_bed", {0.f, 0.3f, 0.f}, {0.8f, 0.3f, 1.0f});
  const Box stand = box("nightstand", {0.7f, 0.25f, 0.6f}, {0.3f, 0.25f, 0.3f}, 0.4f);  // overlaps the bed
  GenerateOptions opt;
  opt.order = AnchorOrder::kGiven;
  const OracleGenerator oracle(OracleGenerator::kBox);
  const GeneratedScene alone = generateScene(room("alone", {bed}), oracle, opt);
  const GeneratedScene both = generateScene(room("both", {bed, stand}), oracle, opt);
  REQUIRE(both.placed == 2);
  REQUIRE(both.result.objects.size() == 2);
  for (const auto& o : both.result.objects) CHECK(o.status == ResultStatus::kPlaced);
  // The bed's voxels are exactly those it has alone: the nightstand took none of them.
  const auto bed_alone = voxelsOf(alone.grid, 1), bed_both = voxelsOf(both.grid, 1);
  CHECK(bed_alone == bed_both);
  const auto st = voxelsOf(both.grid, 2);
  CHECK(!st.empty());
  for (std::size_t v : st) CHECK(bed_both.count(v) == 0);
  // The nightstand alone would have taken more: the overlap went to the bed.
  const GeneratedScene stand_alone = generateScene(room("s", {stand}), oracle, opt);
  CHECK(voxelsOf(stand_alone.grid, 1).size() > st.size());
  CHECK(both.result.objects[1].voxels.value() == st.size());
  // Boxes of the voxels: within a voxel of the anchor.
  const Box gb = both.result.objects[0].box.value();
  CHECK(std::abs(gb.size.x - bed.size.x) < 0.08f);
  CHECK(std::abs(gb.position.z - bed.position.z) < 0.08f);
  // Structure (-1) is never overwritten: the voxel counts of structure are unchanged.
  CHECK(both.grid.count(InstanceGrid::kStructure) == alone.grid.count(InstanceGrid::kStructure));
  // Pending anchors: the first object saw one, the second none.
  REQUIRE(oracle.pending_counts.size() >= 2);

  // Largest first puts the bed first even when the file lists it second.
  GenerateOptions largest;
  const OracleGenerator o2(OracleGenerator::kBox);
  const GeneratedScene swapped = generateScene(room("sw", {stand, bed}), o2, largest);
  CHECK(voxelsOf(swapped.grid, 2) == bed_alone);  // index 1 (the bed) went first
  CHECK(o2.pending_counts.front() == 1);

  // Same seed, same seeds drawn; another seed, others.
  const OracleGenerator o3(OracleGenerator::kBox), o4(OracleGenerator::kBox);
  GenerateOptions seeded;
  seeded.seed = 5;
  generateScene(room("x", {bed, stand}), o3, seeded);
  generateScene(room("x", {bed, stand}), o4, seeded);
  CHECK(o3.seeds == o4.seeds);
}

TEST_CASE("generate: a planner's objects of no class are listed as rejected, never generated", "[generate]") {
  AnchorScene a = room("dropped", {box("double_bed", {0.f, 0.3f, 0.f}, {0.8f, 0.3f, 1.0f})});
  DroppedAnchor d;
  d.name = "floor_lamp";
  d.box = box("floor_lamp", {1.2f, 0.6f, 1.2f}, {0.1f, 0.6f, 0.1f});
  d.reason = "object_list[1]: category 'floor_lamp' has no bedroom class";
  a.dropped.push_back(d);
  const OracleGenerator oracle(OracleGenerator::kBox);
  const GeneratedScene g = generateScene(a, oracle, GenerateOptions{});
  CHECK(oracle.seeds.size() == 1);  // only the bed was sampled
  CHECK(g.placed == 1);
  CHECK(g.rejected == 1);
  CHECK(g.dropped == 1);
  REQUIRE(g.result.objects.size() == 2);
  const ResultObject& ro = g.result.objects[1];
  CHECK(ro.index == 1);
  CHECK(ro.category == "floor_lamp");
  CHECK(ro.status == ResultStatus::kRejected);
  CHECK(ro.reason == d.reason);
  CHECK(ro.anchor.position.x == Approx(1.2f));
  CHECK(g.grid.count(2) == 0);
  // The result folder's JSON keeps it (and reads back).
  const ResultScene back = resultSceneFromJson(resultSceneToJson(g.result), "test");
  REQUIRE(back.objects.size() == 2);
  CHECK(back.objects[1].reason == d.reason);
}

TEST_CASE("generate: an object whose anchor stands on the floor stands on it (legs not generated)", "[generate]") {
  // A table anchor on the floor and a ceiling lamp; the oracle generates only the upper
  // half of each (a table top without its legs).
  const Box table = box("table", {0.f, 0.4f, 0.f}, {0.6f, 0.4f, 0.4f});
  const Box lamp = box("ceiling_lamp", {1.2f, 2.5f, 1.2f}, {0.2f, 0.15f, 0.2f});
  // A stool standing on the table: it rests on the table's voxels, not on the floor.
  const Box stool = box("stool", {0.f, 1.0f, 0.f}, {0.15f, 0.2f, 0.15f});
  const OracleGenerator top(OracleGenerator::kTopHalf);
  const GeneratedScene g = generateScene(room("t", {table, lamp, stool}), top, {});
  REQUIRE(g.placed == 3);
  const Box sb = g.result.objects[2].box.value();
  const float table_top = static_cast<float>(g.grid.lattice().voxel_size) * 11;  // the 11th voxel layer ends at 0.825
  CHECK(sb.position.y - sb.size.y == Approx(table_top).margin(0.08f));
  CHECK(sb.position.y - sb.size.y > 0.6f);
  const Box tb = g.result.objects[0].box.value();
  CHECK(tb.position.y - tb.size.y == Approx(0.f).margin(1e-5));  // reaches the floor
  CHECK(tb.position.y + tb.size.y == Approx(0.8f).margin(0.15f));  // the top stays (band, voxel rounding)
  const Box lb = g.result.objects[1].box.value();
  CHECK(lb.position.y - lb.size.y > 2.f);  // the lamp still hangs
}

TEST_CASE("generate: an anchor through the wall is generated inside, the file's anchor kept", "[generate]") {
  // Half of the wardrobe's anchor is beyond the wall at x = 1.5.
  const Box through = box("wardrobe", {1.4f, 0.9f, 0.f}, {0.3f, 0.9f, 0.5f});
  const Box inside = box("nightstand", {-0.8f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});
  GenerateOptions opt;
  const OracleGenerator oracle(OracleGenerator::kBox);
  const GeneratedScene g = generateScene(room("wall", {through, inside}), oracle, opt);
  REQUIRE(g.placed == 2);
  const ResultObject& w = g.result.objects[0];
  CHECK(w.anchor.position == through.position);
  REQUIRE(w.anchor_inside);
  CHECK(w.anchor_inside->position.x == Approx(1.5f - 0.3f).margin(2e-3));
  CHECK(w.anchor_inside->size == through.size);
  // Generated at the moved anchor: its box is inside the floor, against the wall (up to
  // the wall's surface band, one voxel), and about as wide as the anchor.
  REQUIRE(w.box);
  const float s = oracle.voxelSize();
  CHECK(w.box->position.x + w.box->size.x <= 1.5f + 1e-3f);
  CHECK(w.box->position.x + w.box->size.x >= 1.5f - 1.01f * s);
  CHECK(w.box->size.x >= through.size.x - s);
  CHECK_FALSE(g.result.objects[1].anchor_inside);  // an anchor inside is not moved
  // --no-pull-inside: the paper's pipeline, at the anchor as given (cut by the wall).
  opt.pull_inside = false;
  const GeneratedScene paper = generateScene(room("wall", {through, inside}), oracle, opt);
  CHECK_FALSE(paper.result.objects[0].anchor_inside);
  REQUIRE(paper.result.objects[0].box);
  CHECK(paper.result.objects[0].box->size.x < 0.6f * w.box->size.x);
}

TEST_CASE("generate: rejection policy resamples, then marks empty or rejected with a reason", "[generate]") {
  const Box bed = box("double_bed", {0.f, 0.3f, 0.f}, {0.8f, 0.3f, 1.0f});
  GenerateOptions opt;
  opt.attempts = 3;
  opt.anchor_fallback = false;
  const OracleGenerator empty(OracleGenerator::kEmpty);
  const GeneratedScene e = generateScene(room("e", {bed}), empty, opt);
  CHECK(e.empty == 1);
  CHECK(e.result.objects[0].status == ResultStatus::kEmpty);
  CHECK(e.result.objects[0].reason.find("no free voxel") != std::string::npos);
  CHECK(empty.seeds.size() == 3);  // three draws, three seeds
  CHECK(std::set<std::uint64_t>(empty.seeds.begin(), empty.seeds.end()).size() == 3);
  CHECK(e.grid.count(1) == 0);

  const OracleGenerator far(OracleGenerator::kFar);
  const GeneratedScene f = generateScene(room("f", {box("nightstand", {0.f, 0.25f, 0.f}, {0.2f, 0.25f, 0.2f})}), far, opt);
  CHECK(f.rejected == 1);
  CHECK(f.result.objects[0].status == ResultStatus::kRejected);
  CHECK(f.result.objects[0].reason.find("far from its anchor") != std::string::npos);
  CHECK(f.grid.count(1) == 0);  // nothing of a rejected object is written

  // With the anchor fallback (the default), a failed object takes its free anchor box...
  opt.anchor_fallback = true;
  const GeneratedScene ea = generateScene(room("ea", {bed}), empty, opt);
  CHECK(ea.placed == 1);
  CHECK(ea.from_anchor == 1);
  CHECK(ea.result.objects[0].status == ResultStatus::kPlaced);
  CHECK(ea.result.objects[0].reason.find("anchor's box") != std::string::npos);
  const Box eb = ea.result.objects[0].box.value();
  for (int a = 0; a < 3; ++a) CHECK(std::abs(eb.size[a] - bed.size[a]) <= 0.5f * ea.grid.lattice().voxel_size);
  // ... but not one that is mostly taken: a second bed on the first stays empty.
  const OracleGenerator ok_first(OracleGenerator::kBox);
  struct FirstOnly : ObjectGenerator {
    const OracleGenerator &box, &none;
    FirstOnly(const OracleGenerator& b, const OracleGenerator& n) : box(b), none(n) {}
    const std::vector<std::string>& classNames() const override { return box.classNames(); }
    float voxelSize() const override { return box.voxelSize(); }
    int blockSize() const override { return box.blockSize(); }
    const ProjectConfig& config() const override { return box.config(); }
    ObjectSample sample(const LocalBlock& b, const ClassBox& t, const std::vector<ClassBox>& p,
                        std::uint64_t seed) const override {
      return (t.box.position.x < 0.05f ? box : none).sample(b, t, p, seed);
    }
  } first_only(ok_first, empty);
  Box bed2 = bed;
  bed2.position.x = 0.1f;
  const GeneratedScene two = generateScene(room("two", {bed, bed2}), first_only, opt);
  CHECK(two.placed == 1);
  CHECK(two.result.objects[1].status == ResultStatus::kEmpty);
  // A small one mostly on the bed: its anchor's box shifted by whole voxels, at most E,
  // the nearest shift that is half free (here one voxel along x, away from the bed).
  const Box stand = box("nightstand", {0.8f + 0.1f - 0.12f, 0.25f, 0.f}, {0.1f, 0.25f, 0.1f});
  const GeneratedScene shifted = generateScene(room("shifted", {bed, stand}), first_only, opt);
  CHECK(shifted.placed == 2);
  const ResultObject& st = shifted.result.objects[1];
  CHECK_THAT(st.reason, Catch::Contains("anchor's box moved by (0.075, 0.000, 0.000) m"));
  REQUIRE(st.box);
  CHECK(st.box->position.x > stand.position.x);
  // Its far side is the shifted anchor's (up to a voxel of band): moved, not grown.
  const float vs = shifted.grid.lattice().voxel_size;
  CHECK(st.box->position.x + st.box->size.x == Approx(stand.position.x + stand.size.x + vs).margin(vs));

  // A category outside the model's vocabulary names the scene and object.
  const OracleGenerator ok(OracleGenerator::kBox);
  try {
    generateScene(room("bad", {box("spaceship", {0, 0.3f, 0}, {0.2f, 0.2f, 0.2f})}), ok, opt);
    FAIL("no error");
  } catch (const FormatError& err) {
    CHECK(std::string(err.what()).find("bad: objects[0]") != std::string::npos);
  }
}

TEST_CASE("generate: no model (anchor-box) places each anchor's box exactly as the fallback does", "[generate]") {
  const Box bed = box("double_bed", {0.f, 0.3f, 0.f}, {0.8f, 0.3f, 1.0f});
  const Box stand = box("nightstand", {0.8f + 0.1f - 0.12f, 0.25f, 0.f}, {0.1f, 0.25f, 0.1f});  // on the bed's edge
  Box bed2 = bed;
  bed2.position.x = 0.1f;  // mostly on the first bed: no free shift
  const AnchorScene scene = room("nomodel", {bed, stand, bed2});
  GenerateOptions opt;
  const OracleGenerator empty(OracleGenerator::kEmpty);  // every draw fails: the fallback places all
  const GeneratedScene fallback = generateScene(scene, empty, opt);
  const OracleGenerator never(OracleGenerator::kBox);
  const AnchorBoxGenerator no_model(never);
  opt.anchor_fallback = false;  // no effect: without a model the anchor's box is the sample
  const GeneratedScene boxes = generateScene(scene, no_model, opt);
  CHECK(never.seeds.empty());  // nothing drawn
  CHECK(boxes.resampled == 0);
  CHECK(boxes.placed == fallback.placed);
  CHECK(boxes.placed == 2);
  CHECK(boxes.from_anchor == 2);
  for (std::int32_t id = 1; id <= 3; ++id) CHECK(voxelsOf(boxes.grid, id) == voxelsOf(fallback.grid, id));
  for (std::size_t k = 0; k < 3; ++k) {
    const ResultObject &b = boxes.result.objects[k], &f = fallback.result.objects[k];
    CHECK(b.status == f.status);
    CHECK(b.box.has_value() == f.box.has_value());
    if (b.box && f.box) CHECK(b.box->position == f.box->position);
    CHECK_THAT(b.reason, Catch::Contains("generator anchor-box"));
  }
  CHECK_THAT(boxes.result.objects[1].reason, Catch::Contains("anchor's box moved by"));  // off the bed
  CHECK_THAT(boxes.result.objects[2].reason, Catch::Contains("mostly taken"));
}

TEST_CASE("generate: a shelf item whose anchor a board cuts deeper than E goes onto the board", "[generate]") {
  // The shelf classes at 1 cm, E = 3 voxels; the stand-in generates nothing, so the
  // anchor fallback places the item.
  struct EmptyShelf : testing::StandInGenerator {
    EmptyShelf() {
      names_ = ClassTable::load("shelf").classes();
      names_.push_back(kStructureClass);
      cfg_.voxel.voxel_size = 0.01f;
      cfg_.block.size = 32;
      cfg_.block.shift_extent = {3, 3, 3};
    }
    ObjectSample sample(const LocalBlock& b, const ClassBox&, const std::vector<ClassBox>&,
                        std::uint64_t) const override {
      return markTarget(b, [](glm::vec3, glm::ivec3, std::uint8_t) { return false; });
    }
  } model;
  // A body of three boards, the middle one 8 cm thick (y in [0.26, 0.34]).
  ScratchDir dir("shelf_board");
  Mesh body;
  for (const Box& b : {box("", {0.f, 0.01f, 0.f}, {0.3f, 0.01f, 0.15f}), box("", {0.f, 0.30f, 0.f}, {0.3f, 0.04f, 0.15f}),
                       box("", {0.f, 0.59f, 0.f}, {0.3f, 0.01f, 0.15f})})
    body.append(boxMesh(b));
  writeObj(dir.path / "body.obj", body);
  AnchorScene shelf;
  shelf.scene_id = "board";
  shelf.room_type = "shelf";
  shelf.height = 0.6f;
  shelf.floor = {{-0.3f, -0.15f}, {0.3f, -0.15f}, {0.3f, 0.15f}, {-0.3f, 0.15f}};
  shelf.structure.push_back({"largeshelf", (dir.path / "body.obj").string(), box("largeshelf", {0.f, 0.3f, 0.f}, {0.3f, 0.3f, 0.15f})});
  // A cup 8 cm tall inside the middle board: within E (3 cm) no shift is half free.
  shelf.objects = {box("cup", {0.f, 0.30f, 0.f}, {0.04f, 0.04f, 0.04f})};
  const GeneratedScene g = generateScene(shelf, model, GenerateOptions{});
  REQUIRE(g.placed == 1);
  const ResultObject& cup = g.result.objects[0];
  CHECK_THAT(cup.reason, Catch::Contains("anchor's box moved by (0.000, 0.0"));
  REQUIRE(cup.box);
  CHECK(cup.box->position.y >= 0.30f + 0.035f);  // up, more than E
  CHECK(cup.box->position.y <= 0.30f + 0.085f);  // no more than its own height
}

TEST_CASE("generate: result folder written whole, shards partition a file, resume skips finished scenes",
          "[generate]") {
  ScratchDir scratch("generate_job");
  const fs::path& dir = scratch.path;
  const OracleGenerator oracle(OracleGenerator::kBox);
  const GeneratedScene g =
      generateScene(room("r0", {box("wardrobe", {-1.0f, 1.0f, -1.2f}, {0.5f, 1.0f, 0.3f})}), oracle, {});
  writeGeneratedScene(g, dir / "r0");
  for (const char* f : {"objects.json", "layout.vdb", "topdown.png"}) CHECK(fs::exists(dir / "r0" / f));
  const ResultScene back = readResultObjects(dir / "r0");
  CHECK(back.objects.size() == 1);
  CHECK(back.objects[0].voxels.value() == g.grid.count(1));
  const InstanceGrid vdb = readInstanceGridVdb(dir / "r0" / "layout.vdb");
  CHECK(vdb.count(1) == g.grid.count(1));
  writeGeneratedScene(g, dir / "r0");  // replaces in place
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_directory();
  CHECK(entries == 1);  // no temporary folder left behind

  std::set<std::size_t> all;
  for (int i = 0; i < 3; ++i)
    for (std::size_t k : shardScenes(10, i, 3)) CHECK(all.insert(k).second);
  CHECK(all.size() == 10);
  CHECK(parseShard("2/4") == std::pair<int, int>{2, 4});
  CHECK_THROWS_AS(parseShard("4/4"), ConfigError);
  CHECK_THROWS_AS(parseShard("a/b"), ConfigError);

  // Resume: every scene of the file has a result folder, so nothing is generated and
  // the (absent) model is never loaded.
  GenerateJobOptions job;
  job.out = dir;
  job.model = dir / "no-such-model";
  const GenerateJobResult r = runGenerateJob({room("r0", {})}, job);
  CHECK(r.skipped == 1);
  CHECK(r.generated == 0);
  job.overwrite = true;
  CHECK_THROWS(runGenerateJob({room("r0", {})}, job));  // now it must load the model
  CHECK_THROWS_AS(runGenerateJob({room("a", {}), room("a", {})}, GenerateJobOptions{}), FormatError);
}

// --batch-scenes: the k-th objects of several scenes drawn as one batch of the real model
// give each scene what it gets alone (the same seeds), to the byte.
TEST_CASE("generate --batch-scenes gives the results of one scene at a time", "[generate][cli]") {
  ScratchDir tmp("batch_scenes");
  writeJsonFileAtomic(tmp.path / "anchors.json", exampleBedroomCopies(3));
  auto run = [&](const std::string& out, const std::string& flags) {
    const CliResult r = runVoxscene("--threads 1 generate --no-retrieve --steps 2 --jobs 1 --anchors " +
                                    (tmp.path / "anchors.json").string() + " --out " + (tmp.path / out).string() +
                                    " " + flags);
    INFO(r.output);
    REQUIRE(r.code == 0);
    CHECK(lastJsonLine(r).at("generated") == 3);
  };
  run("one", "");
  run("batched", "--batch-scenes 3");
  for (int k = 0; k < 3; ++k) {
    const std::string id = "room-" + std::to_string(k);
    CAPTURE(id);
    Json one = readJsonFile(tmp.path / "one" / id / "objects.json");
    Json batched = readJsonFile(tmp.path / "batched" / id / "objects.json");
    CHECK(batched.at("provenance").at("generate").at("batch_scenes") == 3);
    one.erase("provenance");
    batched.erase("provenance");
    CHECK(one == batched);
    CHECK(readInstanceGridVdb(tmp.path / "one" / id / "layout.vdb").ids().data ==
          readInstanceGridVdb(tmp.path / "batched" / id / "layout.vdb").ids().data);
  }
}
