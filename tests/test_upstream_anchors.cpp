// Upstream anchor adapters (docs/formats.md §4, `generate --anchor-format`): tiny inline samples
// of each format, written at run time (the .npz with libzip and hand-made .npy bytes).
#include <unistd.h>
#include <zip.h>

#include <catch2/catch.hpp>

#include "test_npy.h"
#include "test_zip.h"
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/upstream_anchors.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

using testnpy::npy;
using testnpy::npyBytes;

// A 0-d '<U<n>' string array.
std::string npyString(const std::string& s) {
  std::vector<std::uint32_t> cps(s.begin(), s.end());
  return npyBytes("<U" + std::to_string(s.size()), {}, cps.data(), cps.size() * 4);
}

using testzip::writeZip;

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

int bedroomIndex(const std::string& cls) { return ClassTable::load("bedroom").indexOf(cls); }

Json oneHot(int k, int columns) {
  Json row = Json::array();
  for (int c = 0; c < columns; ++c) row.push_back(c == k ? 1 : 0);
  return row;
}

Polygon2 square(float h) { return {{-h, -h}, {h, -h}, {h, h}, {-h, h}}; }

// An ATISS / DiffuScene boxes.npz: 3 slots over the 21 bedroom classes + start/end; the
// last slot's argmax is the "end" column. The floor is a square of two triangles.
std::vector<std::pair<std::string, std::string>> atissEntries() {
  const std::size_t c = 23;
  std::vector<std::uint8_t> labels(3 * c, 0);
  labels[0 * c + bedroomIndex("double_bed")] = 1;
  labels[1 * c + bedroomIndex("nightstand")] = 1;
  labels[2 * c + 22] = 1;
  const std::vector<double> translations = {0.5, 0.3, -0.25, 1.5, 0.25, 1.2, 0, 0, 0};
  const std::vector<float> sizes = {0.8f, 0.3f, 1.0f, 0.2f, 0.25f, 0.2f, 0.1f, 0.1f, 0.1f};
  const std::vector<float> angles = {4.0f, 0.0f, 0.0f};
  const std::vector<float> verts = {-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, -2, 2, 0, 2, -2, 0, 2};
  const std::vector<std::int64_t> faces = {0, 1, 2, 3, 4, 5};
  return {{"class_labels.npy", npy("|b1", {3, c}, labels)},
          {"translations.npy", npy("<f8", {3, 3}, translations)},
          {"sizes.npy", npy("<f4", {3, 3}, sizes, 2)},
          {"angles.npy", npy("<f4", {3, 1}, angles)},
          {"floor_plan_vertices.npy", npy("<f4", {6, 3}, verts)},
          {"floor_plan_faces.npy", npy("<i8", {2, 3}, faces)},
          {"scene_id.npy", npyString("Bedroom-803")},
          {"scene_type.npy", npyString("MasterBedroom")},
          {"uids.npy", npy("<i4", {1}, std::vector<std::int32_t>{7})}};
}

void replaceEntry(std::vector<std::pair<std::string, std::string>>& entries, const std::string& name,
                  const std::string& bytes) {
  for (auto& e : entries)
    if (e.first == name) e.second = bytes;
}

}  // namespace

TEST_CASE("upstream anchors: format names", "[anchors]") {
  CHECK(parseAnchorFormat("native") == AnchorFormat::kNative);
  CHECK(parseAnchorFormat("atiss") == AnchorFormat::kAtiss);
  CHECK(parseAnchorFormat("DiffuScene") == AnchorFormat::kAtiss);
  CHECK(parseAnchorFormat("physcene") == AnchorFormat::kPhyScene);
  CHECK(parseAnchorFormat("layoutgpt") == AnchorFormat::kLayoutGpt);
  CHECK(parseAnchorFormat("m3dlayout") == AnchorFormat::kM3dLayout);
  CHECK(anchorFormatName(AnchorFormat::kM3dLayout) == "m3dlayout");
  CHECK(parseAnchorFormat("MiDiffusion") == AnchorFormat::kMiDiffusion);
  CHECK(anchorFormatName(AnchorFormat::kMiDiffusion) == "midiffusion");
  CHECK_THROWS_AS(parseAnchorFormat("bogus"), ConfigError);
  CHECK_THROWS_WITH(parseAnchorFormat("bogus"), Catch::Contains("unknown format 'bogus'") &&
                                                    Catch::Contains("physcene") && Catch::Contains("layoutgpt"));
}

TEST_CASE("upstream anchors: ATISS / DiffuScene boxes.npz", "[anchors]") {
  ScratchDir dir("upstream_atiss_npz");
  writeZip(dir.path / "boxes.npz", atissEntries());
  const auto scenes = readUpstreamAnchors(dir.path / "boxes.npz", AnchorFormat::kAtiss);
  REQUIRE(scenes.size() == 1);
  const AnchorScene& s = scenes[0];
  CHECK(s.scene_id == "Bedroom-803");
  CHECK(s.room_type == "bedroom");  // from scene_type "MasterBedroom"
  CHECK(s.height == Approx(2.8f));
  REQUIRE(s.floor.size() == 4);  // the outline of the two floor triangles
  CHECK(signedArea(s.floor) == Approx(16.0));
  REQUIRE(s.objects.size() == 2);  // the "end" slot is dropped
  CHECK(s.objects[0].category == "double_bed");
  CHECK(s.objects[0].position.x == Approx(0.5f));
  CHECK(s.objects[0].position.z == Approx(-0.25f));
  CHECK(s.objects[0].size.z == Approx(1.0f));
  CHECK(s.objects[0].angle == Approx(4.0 - 2 * M_PI));  // wrapped to [-pi, pi)
  CHECK(s.objects[1].category == "nightstand");
  CHECK(s.objects[1].position.y == Approx(0.25f));
  CHECK(s.objects[1].size.y == Approx(0.25f));

  // The option's room type wins over the file's: 23 columns, 24 living-room classes.
  UpstreamOptions opt;
  opt.room_type = "livingroom";
  CHECK_THROWS_AS(readUpstreamAnchors(dir.path / "boxes.npz", AnchorFormat::kAtiss, opt), FormatError);
}

TEST_CASE("upstream anchors: ATISS arrays in JSON, many scenes, an empty one", "[anchors]") {
  ScratchDir dir("upstream_atiss_json");
  const Json j = {{"room_type", "bedroom"},
                  {"scenes", Json::array({Json{{"class_labels", Json::array({oneHot(bedroomIndex("wardrobe"), 21)})},
                                               {"translations", Json::array({Json::array({1, 1, -1.7})})},
                                               {"sizes", Json::array({Json::array({0.9, 1, 0.3})})},
                                               {"angles", Json::array({1.5708})}},
                                          Json{{"class_labels", Json::array()},
                                               {"translations", Json::array()},
                                               {"sizes", Json::array()},
                                               {"angles", Json::array()}}})}};
  writeText(dir.path / "gen.json", j.dump());
  UpstreamOptions opt;
  opt.floor = square(2.f);
  opt.height = 3.f;
  const auto scenes = readUpstreamAnchors(dir.path / "gen.json", AnchorFormat::kAtiss, opt);
  REQUIRE(scenes.size() == 2);
  CHECK(scenes[0].scene_id == "gen_0");
  CHECK(scenes[1].scene_id == "gen_1");
  CHECK(scenes[0].height == Approx(3.f));
  CHECK(scenes[0].floor.size() == 4);
  REQUIRE(scenes[0].objects.size() == 1);
  CHECK(scenes[0].objects[0].category == "wardrobe");
  CHECK(scenes[0].objects[0].angle == Approx(1.5708f));
  CHECK(scenes[1].objects.empty());
}

TEST_CASE("upstream anchors: PhyScene batch JSON, objectness < 0 marks a slot", "[anchors]") {
  ScratchDir dir("upstream_physcene");
  const int c = 21;
  const Json scene = {
      {"scene_id", "phy"},
      {"class_labels",
       Json::array({oneHot(bedroomIndex("double_bed"), c), oneHot(0, c), oneHot(bedroomIndex("desk"), c)})},
      {"translations", Json::array({Json::array({0, 0.4, 0}), Json::array({9, 9, 9}), Json::array({1, 0.4, 1})})},
      {"sizes", Json::array({Json::array({1, 0.4, 1.1}), Json::array({0, 0, 0}), Json::array({0.6, 0.4, 0.3})})},
      {"angles", Json::array({Json::array({0}), Json::array({0}), Json::array({-1})})},
      {"objectness", Json::array({Json::array({-0.9}), Json::array({0.8}), Json::array({-0.1})})}};
  // A batch: class_labels [B=2, N=1, C], translations [2, 1, 3], ...
  const Json batch = {
      {"scene_id", "b"},
      {"class_labels",
       Json::array({Json::array({oneHot(bedroomIndex("chair"), c)}), Json::array({oneHot(bedroomIndex("stool"), c)})})},
      {"translations", Json::array({Json::array({Json::array({0, 0.4, 0})}), Json::array({Json::array({1, 0.2, 0})})})},
      {"sizes",
       Json::array({Json::array({Json::array({0.3, 0.4, 0.3})}), Json::array({Json::array({0.2, 0.2, 0.2})})})},
      {"angles", Json::array({Json::array({Json::array({0})}), Json::array({Json::array({0})})})},
      {"objectness", Json::array({Json::array({-1}), Json::array({1})})}};
  writeText(dir.path / "physcene.json", Json::array({scene, batch}).dump());
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  opt.floor = square(2.f);  // PhyScene files name no floor: a room needs one (the user's)
  const auto scenes = readUpstreamAnchors(dir.path / "physcene.json", AnchorFormat::kPhyScene, opt);
  REQUIRE(scenes.size() == 3);
  REQUIRE(scenes[0].objects.size() == 2);  // the empty slot (sizes 0) is never read
  CHECK(scenes[0].objects[0].category == "double_bed");
  CHECK(scenes[0].objects[1].category == "desk");
  CHECK(scenes[0].objects[1].angle == Approx(-1.f));
  CHECK(scenes[1].scene_id == "b_0");
  REQUIRE(scenes[1].objects.size() == 1);
  CHECK(scenes[1].objects[0].category == "chair");
  CHECK(scenes[2].scene_id == "b_1");
  CHECK(scenes[2].objects.empty());
}

TEST_CASE("upstream anchors: LayoutGPT object lists in pixels", "[anchors]") {
  ScratchDir dir("upstream_layoutgpt");
  const Json scenes = Json::array(
      {Json{{"query_id", "q1"},
            {"px_per_metre", 50},
            {"room_size", Json::array({200, 150})},  // 4 m x 3 m: floor [-2, 2] x [-1.5, 1.5]
            {"object_list", Json::array({Json::array({"double bed", Json{{"length", 100},
                                                                         {"width", 80},
                                                                         {"height", 50},
                                                                         {"left", 100},
                                                                         {"top", 75},
                                                                         {"depth", 25},
                                                                         {"orientation", 90}}}),
                                         Json::array({"King-size Bed", Json{{"length", 100},
                                                                            {"width", 100},
                                                                            {"height", 50},
                                                                            {"left", 50},
                                                                            {"top", 50},
                                                                            {"depth", 25},
                                                                            {"orientation", 0}}})})}},
       // No scale in the file: the room size against the user's 4 m floor (100 px/m).
       Json{{"room_size", Json::array({400, 400})},
            {"object_list", Json::array({Json::array({"Nightstands", Json{{"length", "40px"},
                                                                          {"width", "40px"},
                                                                          {"height", "50px"},
                                                                          {"left", "20px"},
                                                                          {"top", 380},
                                                                          {"depth", 25},
                                                                          {"orientation", "-90 degrees"}}})})}}});
  writeText(dir.path / "layout.json", scenes.dump());
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  opt.floor = square(2.f);
  const auto out = readUpstreamAnchors(dir.path / "layout.json", AnchorFormat::kLayoutGpt, opt);
  REQUIRE(out.size() == 2);
  CHECK(out[0].scene_id == "q1");
  REQUIRE(out[0].objects.size() == 2);
  const Box& bed = out[0].objects[0];
  CHECK(bed.category == "double_bed");
  CHECK(bed.size.x == Approx(1.0f));
  CHECK(bed.size.y == Approx(0.5f));
  CHECK(bed.size.z == Approx(0.8f));
  // The file's room (room_size at 50 px/m) wins over the user's floor: min corner (-2, -1.5).
  CHECK(signedArea(out[0].floor) == Approx(12.0));
  CHECK(bed.position.x == Approx(0.0f).margin(1e-6));
  CHECK(bed.position.y == Approx(0.5f));
  CHECK(bed.position.z == Approx(0.0f).margin(1e-6));
  CHECK(bed.angle == Approx(M_PI / 2));
  CHECK(out[0].objects[1].category == "double_bed");  // a 3D-FUTURE alias
  // A near miss by spelling is not snapped: no table names "Nightstands", so it is
  // dropped where it stood, with the nearest class named in the reason.
  CHECK(out[1].objects.empty());
  REQUIRE(out[1].dropped.size() == 1);
  const DroppedAnchor& ns = out[1].dropped[0];
  CHECK(ns.name == "Nightstands");
  CHECK_THAT(ns.reason, Catch::Contains("object_list[0]") && Catch::Contains("unknown category 'Nightstands'") &&
                            Catch::Contains("'nightstand'"));
  CHECK(ns.box.size.x == Approx(0.2f));
  CHECK(ns.box.position.x == Approx(-1.8f));
  CHECK(ns.box.position.z == Approx(1.8f));
  CHECK(ns.box.angle == Approx(-M_PI / 2));
  CHECK(signedArea(out[1].floor) == Approx(16.0));

  // Without the user's floor, the same; the option's scale wins over the file's.
  UpstreamOptions bare;
  bare.room_type = "bedroom";
  writeText(dir.path / "one.json", scenes[0].dump());
  const auto one = readUpstreamAnchors(dir.path / "one.json", AnchorFormat::kLayoutGpt, bare);
  REQUIRE(one.size() == 1);
  CHECK(signedArea(one[0].floor) == Approx(12.0));
  CHECK(one[0].objects[1].position.x == Approx(-1.0f));
  bare.px_per_metre = 100;
  const auto scaled = readUpstreamAnchors(dir.path / "one.json", AnchorFormat::kLayoutGpt, bare);
  CHECK(signedArea(scaled[0].floor) == Approx(3.0));
  CHECK(scaled[0].objects[0].size.x == Approx(0.5f));
  bare.px_per_metre = 0;
  // No scale and no floor to infer one from.
  writeText(dir.path / "two.json", scenes[1].dump());
  CHECK_THROWS_AS(readUpstreamAnchors(dir.path / "two.json", AnchorFormat::kLayoutGpt, bare), ConfigError);
  // A name like no class is dropped, or with the error policy an error.
  Json far = scenes[0];
  far["object_list"][1][0] = "spaceship";
  writeText(dir.path / "far.json", far.dump());
  const auto dropped = readUpstreamAnchors(dir.path / "far.json", AnchorFormat::kLayoutGpt, bare);
  REQUIRE(dropped[0].objects.size() == 1);
  REQUIRE(dropped[0].dropped.size() == 1);
  CHECK_THAT(dropped[0].dropped[0].reason, !Catch::Contains("nearest"));
  bare.unknown_category = UnknownCategory::kError;
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "far.json", AnchorFormat::kLayoutGpt, bare),
                    Catch::Contains("object_list[1]") && Catch::Contains("unknown category 'spaceship'"));
  bare.unknown_category = UnknownCategory::kDrop;
  // A bad extent names the object and the field.
  Json bad = scenes[0];
  bad["object_list"][1][1]["width"] = 0;
  writeText(dir.path / "bad.json", bad.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "bad.json", AnchorFormat::kLayoutGpt, bare),
                    Catch::Contains("scene 'q1'") && Catch::Contains("object_list[1]") && Catch::Contains("width"));
}

TEST_CASE("upstream anchors: M3DLayout class names", "[anchors]") {
  ScratchDir dir("upstream_m3d");
  Json s = {
      {"scene_id", "m3d-1"},
      {"room_type", "bedroom"},
      {"floor", Json::array({Json::array({-2, -2}), Json::array({2, -2}), Json::array({2, 2}), Json::array({-2, 2})})},
      {"class_names", Json::array({"single_bed", "TV Stand"})},
      {"translations", Json::array({Json::array({0, 0.3, 0}), Json::array({1, 0.3, 1})})},
      {"sizes", Json::array({Json::array({0.5, 0.3, 1}), Json::array({0.6, 0.3, 0.2})})},
      {"angles", Json::array({0.5, -0.5})}};
  writeText(dir.path / "m3d.json", s.dump());
  const auto scenes = readUpstreamAnchors(dir.path / "m3d.json", AnchorFormat::kM3dLayout);
  REQUIRE(scenes.size() == 1);
  REQUIRE(scenes[0].objects.size() == 2);
  CHECK(scenes[0].objects[0].category == "single_bed");
  CHECK(scenes[0].objects[1].category == "tv_stand");
  CHECK(scenes[0].objects[1].angle == Approx(-0.5f));
  CHECK(signedArea(scenes[0].floor) == Approx(16.0));

  // configs/upstream/m3dlayout.json: a dresser is a cabinet; a floor lamp no bedroom
  // class (dropped); an unknown name dropped too, or with the error policy an error.
  s["class_names"] = Json::array({"dresser", "floor_lamp"});
  writeText(dir.path / "m3d.json", s.dump());
  const auto syn = readUpstreamAnchors(dir.path / "m3d.json", AnchorFormat::kM3dLayout);
  REQUIRE(syn[0].objects.size() == 1);
  CHECK(syn[0].objects[0].category == "cabinet");
  REQUIRE(syn[0].dropped.size() == 1);
  CHECK(syn[0].dropped[0].name == "floor_lamp");
  CHECK(syn[0].dropped[0].box.position.x == Approx(1.f));
  CHECK_THAT(syn[0].dropped[0].reason, Catch::Contains("class_names[1]") && Catch::Contains("m3dlayout.json"));
  s["class_names"][1] = "spaceship";
  writeText(dir.path / "m3d.json", s.dump());
  UpstreamOptions strict;
  strict.unknown_category = UnknownCategory::kError;
  CHECK_THROWS_WITH(
      readUpstreamAnchors(dir.path / "m3d.json", AnchorFormat::kM3dLayout, strict),
      Catch::Contains("m3d-1") && Catch::Contains("class_names[1]") && Catch::Contains("unknown category 'spaceship'"));
}

TEST_CASE("upstream anchors: errors name the file, scene and field", "[anchors]") {
  ScratchDir dir("upstream_errors");
  UpstreamOptions opt;
  opt.room_type = "bedroom";

  // Arrays of mismatched lengths.
  const Json mismatched = {{"scene_id", "mm"},
                           {"class_labels", Json::array({oneHot(0, 21), oneHot(1, 21)})},
                           {"translations", Json::array({Json::array({0, 0, 0}), Json::array({1, 0, 0})})},
                           {"sizes", Json::array({Json::array({0.5, 0.5, 0.5})})},
                           {"angles", Json::array({0, 0})}};
  writeText(dir.path / "mm.json", mismatched.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "mm.json", AnchorFormat::kAtiss, opt),
                    Catch::Contains("mm.json") && Catch::Contains("scene 'mm'") &&
                        Catch::Contains("sizes has 1 rows") && Catch::Contains("translations has 2"));

  // A zero size.
  Json zero = mismatched;
  zero["sizes"] = Json::array({Json::array({0.5, 0.5, 0.5}), Json::array({0.5, 0.5, 0})});
  writeText(dir.path / "zero.json", zero.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "zero.json", AnchorFormat::kAtiss, opt),
                    Catch::Contains("sizes[1][2] must be a positive half extent"));

  // No room type anywhere.
  CHECK_THROWS_AS(readUpstreamAnchors(dir.path / "zero.json", AnchorFormat::kAtiss), ConfigError);

  // An .npz whose one entry is replaced must be refused with a message naming it.
  auto refusedWith = [&](const char* zip, const char* entry, const std::string& bytes,
                         const std::string& a, const std::string& b) {
    auto entries = atissEntries();
    replaceEntry(entries, entry, bytes);
    writeZip(dir.path / zip, entries);
    CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / zip, AnchorFormat::kAtiss),
                      Catch::Contains(a) && Catch::Contains(b));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  refusedWith("nan.npz", "translations.npy", npy("<f8", {3, 3}, std::vector<double>{0, nan, 0, 1, 0, 1, 0, 0, 0}),
              "Bedroom-803", "translations[0][1] is not finite");

  // Strings where numbers belong (a '<U1' array of the right shape).
  const std::vector<std::uint32_t> letters = {'a', 'b', 'c'};
  refusedWith("text.npz", "angles.npy", npy("<U1", {3, 1}, letters), "angles", "expected numbers, got strings");

  // Bad .npy headers: no magic, fortran order, big-endian, a header that is no dict.
  const std::vector<float> nine(9, 0.5f);
  refusedWith("magic.npz", "sizes.npy", "not an npy file at all", "sizes.npy", "bad .npy header");
  refusedWith("fortran.npz", "sizes.npy", npy("<f4", {3, 3}, nine, 1, true), "sizes.npy", "fortran_order");
  refusedWith("endian.npz", "sizes.npy", npy(">f4", {3, 3}, nine), "sizes.npy", "unsupported dtype '>f4'");
  std::string broken = npy("<f4", {3, 3}, nine);
  broken[10] = '[';  // the header dict's '{'
  refusedWith("dict.npz", "sizes.npy", broken, "sizes.npy", "bad .npy header");
  // Data shorter than the shape.
  refusedWith("short.npz", "sizes.npy", npy("<f4", {4, 3}, nine), "sizes.npy", "shorter");

  // Not a zip; not JSON; no file.
  writeText(dir.path / "junk.npz", "this is no zip");
  CHECK_THROWS_AS(readUpstreamAnchors(dir.path / "junk.npz", AnchorFormat::kAtiss), FormatError);
  writeText(dir.path / "junk.json", "{\"translations\": [");
  CHECK_THROWS_AS(readUpstreamAnchors(dir.path / "junk.json", AnchorFormat::kAtiss, opt), FormatError);
  CHECK_THROWS_AS(readUpstreamAnchors(dir.path / "missing.json", AnchorFormat::kAtiss, opt), IoError);
}

// LayoutGPT's released files (llm_output/3D/gpt4.<room>.k-similar.k_<K>.px_regular.json,
// written by run_layoutgpt_3d.py): tests/data/upstream holds files of exactly that
// structure (a list of {iter, object_list, prompt, query_id}, json.dump indent 4, sorted
// keys, integer-valued floats) with invented rooms.
const fs::path kUpstreamData = fs::path(VOXSCENE_SOURCE_DIR) / "tests" / "data" / "upstream";

TEST_CASE("upstream anchors: LayoutGPT's released bedroom file, room type, size and scale from the prompt",
          "[anchors]") {
  const auto out = readUpstreamAnchors(kUpstreamData / "layoutgpt_release_bedroom.json", AnchorFormat::kLayoutGpt);
  REQUIRE(out.size() == 2);
  const AnchorScene& a = out[0];
  CHECK(a.scene_id == "00000000-0000-4000-8000-000000000001_Bedroom-1");
  CHECK(a.room_type == "bedroom");
  // 256 px = 3.5 m: "max length 256px, max width 219px" is 3.5 x 2.994 m.
  const double ppm = 256.0 / 3.5;
  CHECK(signedArea(a.floor) == Approx(3.5 * (219 / ppm)).epsilon(1e-5));
  REQUIRE(a.objects.size() == 4);  // the floor lamp dropped
  const Box& bed = a.objects[0];
  CHECK(bed.category == "double_bed");
  CHECK(bed.size.x == Approx(150 / ppm / 2));
  CHECK(bed.size.z == Approx(160 / ppm / 2));
  CHECK(bed.size.y == Approx(60 / ppm / 2));
  // left/top from the floor's min corner (-1.75, -219/ppm/2); depth the centre height.
  CHECK(bed.position.x == Approx(-1.75 + 128 / ppm).margin(1e-5));
  CHECK(bed.position.z == Approx(-219 / ppm / 2 + 80 / ppm));
  CHECK(bed.position.y == Approx(30 / ppm));
  CHECK(a.objects[2].category == "cabinet");  // "dresser", configs/upstream/layoutgpt.json
  CHECK(std::abs(a.objects[2].angle) == Approx(M_PI));  // -180 degrees
  CHECK(a.objects[3].category == "pendant_lamp");
  REQUIRE(a.dropped.size() == 1);
  CHECK(a.dropped[0].name == "floor_lamp");
  CHECK_THAT(a.dropped[0].reason, Catch::Contains("object_list[2]") && Catch::Contains("no bedroom class") &&
                                      Catch::Contains("layoutgpt.json"));
  CHECK(a.dropped[0].box.position.y == Approx(60 / ppm));
  CHECK(out[1].objects.size() == 2);
  CHECK(out[1].objects[1].angle == Approx(-M_PI / 2));
  // The error policy stops at the floor lamp.
  UpstreamOptions strict;
  strict.unknown_category = UnknownCategory::kError;
  CHECK_THROWS_WITH(
      readUpstreamAnchors(kUpstreamData / "layoutgpt_release_bedroom.json", AnchorFormat::kLayoutGpt, strict),
      Catch::Contains("Bedroom-1") && Catch::Contains("object_list[2]") && Catch::Contains("floor_lamp"));
  // A prompt without a parsable size names the prompt.
  Json j = readJsonFile(kUpstreamData / "layoutgpt_release_bedroom.json");
  j[0]["prompt"] = "Condition:\nRoom Type: bedroom\nRoom Size: about 3 by 4 metres\n";
  ScratchDir dir("layoutgpt_release");
  writeText(dir.path / "bad.json", j.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "bad.json", AnchorFormat::kLayoutGpt),
                    Catch::Contains("Bedroom-1") && Catch::Contains("prompt") && Catch::Contains("Room Size"));
  j[0]["prompt"] = "Condition:\nRoom Type: attic\nRoom Size: max length 256px, max width 219px\n";
  writeText(dir.path / "bad.json", j.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "bad.json", AnchorFormat::kLayoutGpt),
                    Catch::Contains("Room Type 'attic'"));
}

TEST_CASE("upstream anchors: LayoutGPT's released living-room file needs the scale, from a room size or floors",
          "[anchors]") {
  const fs::path file = kUpstreamData / "layoutgpt_release_livingroom.json";
  // Normalised pixels (shorter side 256 px): without a scale, one message saying so.
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kLayoutGpt),
                    Catch::Contains("LivingDiningRoom-3") && Catch::Contains("scale is missing"));
  // A room size (the user's floor): 256 px over 4 m, so 64 px/m.
  UpstreamOptions sized;
  sized.floor = {{-2.f, -3.125f}, {2.f, -3.125f}, {2.f, 3.125f}, {-2.f, 3.125f}};
  ScratchDir dir("layoutgpt_living");
  Json j = readJsonFile(file);
  writeText(dir.path / "first.json", Json::array({j[0]}).dump());
  const auto one = readUpstreamAnchors(dir.path / "first.json", AnchorFormat::kLayoutGpt, sized);
  REQUIRE(one.size() == 1);
  CHECK(one[0].room_type == "livingroom");  // "living room & dining room"
  CHECK(signedArea(one[0].floor) == Approx(4.0 * 6.25));
  REQUIRE(one[0].objects.size() == 3);
  CHECK(one[0].objects[0].size.x == Approx(160 / 64.0 / 2));
  CHECK(one[0].objects[2].position.z == Approx(-3.125 + 320 / 64.0));
  CHECK(one[0].dropped.size() == 1);
  // A floor per scene: each scene its own scale (the floor's x extent over the prompt's length).
  UpstreamOptions floors;
  floors.floors["00000000-0000-4000-8000-000000000003_LivingDiningRoom-3"] = sized.floor;
  floors.floors["00000000-0000-4000-8000-000000000004_LivingRoom-4"] = {{0.f, 0.f}, {6.f, 0.f}, {6.f, 5.12f}, {0.f, 5.12f}};
  const auto both = readUpstreamAnchors(file, AnchorFormat::kLayoutGpt, floors);
  REQUIRE(both.size() == 2);
  CHECK(both[1].room_type == "livingroom");
  CHECK(signedArea(both[1].floor) == Approx(6.0 * 5.12));
  const Box& tv = both[1].objects[0];  // 300 px over 6 m: 50 px/m, from the floor's min corner (0, 0)
  CHECK(tv.size.x == Approx(1.5f));
  CHECK(tv.position.x == Approx(3.f));
  CHECK(tv.position.z == Approx(0.3f));
  // The floors file as the CLI reads it.
  writeText(dir.path / "floors.json",
            Json{{"a", Json::array({Json::array({0, 0}), Json::array({4, 0}), Json::array({4, 3})})}}.dump());
  CHECK(readFloors(dir.path / "floors.json").at("a").size() == 3);
  writeText(dir.path / "floors.json", Json{{"a", Json::array({Json::array({0, 0})})}}.dump());
  CHECK_THROWS_WITH(readFloors(dir.path / "floors.json"), Catch::Contains("floors.json") && Catch::Contains("a:"));
}

// PhyScene's saved results (scripts/eval/calc_ckl.py, evaluation.generate_result_json):
// one JSON of [S, Nmax, .] lists, raw class scores with a last "empty" column, empty
// slots kept (objectness >= 0), `scene_ids`; no room type and no floor in the file.
TEST_CASE("upstream anchors: PhyScene's saved results JSON, empty slots dropped, ids from scene_ids", "[anchors]") {
  const fs::path file = kUpstreamData / "physcene_release_bedroom.json";
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kPhyScene), Catch::Contains("names no room type"));
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kPhyScene, opt),
                    Catch::Contains("Bedroom-1001") && Catch::Contains("floor is empty"));
  opt.floor = square(2.f);
  opt.floors["SecondBedroom-1002"] = square(1.5f);
  const auto out = readUpstreamAnchors(file, AnchorFormat::kPhyScene, opt);
  REQUIRE(out.size() == 2);
  CHECK(out[0].scene_id == "Bedroom-1001");
  CHECK(out[1].scene_id == "SecondBedroom-1002");
  REQUIRE(out[0].objects.size() == 2);
  CHECK(out[0].objects[0].category == "double_bed");
  CHECK(out[0].objects[1].category == "nightstand");
  CHECK(std::abs(out[0].objects[1].angle) == Approx(M_PI).epsilon(1e-5));
  CHECK(out[0].objects[0].size.x == Approx(0.9f));
  CHECK(signedArea(out[0].floor) == Approx(16.0));
  REQUIRE(out[1].objects.size() == 1);
  CHECK(out[1].objects[0].category == "wardrobe");
  CHECK(signedArea(out[1].floor) == Approx(9.0));  // its own floor (floors)
  // A scene_ids list of the wrong length names the key.
  Json j = readJsonFile(file);
  j["scene_ids"] = Json::array({"only-one"});
  ScratchDir dir("physcene_release");
  writeText(dir.path / "bad.json", j.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "bad.json", AnchorFormat::kPhyScene, opt),
                    Catch::Contains("scene_ids") && Catch::Contains("expected 2 strings"));
}

// M3DLayout's batch output (example.py: {prompt file stem}_results.json): a header, then
// a result a prompt, "success" with its scene ({text, class_names, translations, sizes
// half extents, angles [N][1] radians, Y up}) or "failed" with an error and no scene.
// No room type and no floor in the file.
TEST_CASE("upstream anchors: M3DLayout's _results.json, failed prompts skipped, names by table", "[anchors]") {
  const fs::path file = kUpstreamData / "m3dlayout_release_bedrooms_results.json";
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kM3dLayout),
                    Catch::Contains("names no room type") && Catch::Contains("room_type"));
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kM3dLayout, opt),
                    Catch::Contains("bedrooms_0001") && Catch::Contains("floor is empty") &&
                        Catch::Contains("floors"));
  opt.floor = square(1.7f);
  const auto out = readUpstreamAnchors(file, AnchorFormat::kM3dLayout, opt);
  // Prompt 2 failed ("Prompt is empty"): no scene. Ids as M3DLayout names its GIFs.
  REQUIRE(out.size() == 2);
  CHECK(out[0].scene_id == "bedrooms_0001");
  CHECK(out[1].scene_id == "bedrooms_0003");
  CHECK(out[1].objects.empty());
  const auto& o = out[0].objects;
  REQUIRE(o.size() == 5);
  CHECK(o[0].category == "double_bed");  // M3DLayout has no double_bed: its `bed`, by table
  CHECK(o[1].category == "nightstand");
  CHECK(o[3].category == "wardrobe");
  CHECK(o[4].category == "cabinet");  // chest_of_drawers
  CHECK(o[0].position.y == Approx(0.42f));  // Y up: the bed stands on the floor
  CHECK(o[0].size.y == Approx(0.42f));
  CHECK(o[2].size.z == Approx(0.2f));  // a negative half size read as its magnitude, as M3DLayout's viewer does
  CHECK(std::abs(o[3].angle) == Approx(M_PI).epsilon(1e-5));
  REQUIRE(out[0].dropped.size() == 1);  // the floor lamp: no bedroom class
  CHECK(out[0].dropped[0].name == "floor_lamp");
  CHECK_THAT(out[0].dropped[0].reason, Catch::Contains("class_names[4]") && Catch::Contains("m3dlayout.json"));
  // object_count must agree with the lists; a success without its scene is refused.
  Json j = readJsonFile(file);
  ScratchDir dir("m3dlayout_release");
  j["results"][0]["scene"]["object_count"] = 7;
  writeText(dir.path / "count_results.json", j.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "count_results.json", AnchorFormat::kM3dLayout, opt),
                    Catch::Contains("results[0].scene.object_count") && Catch::Contains("6 entries"));
  j = readJsonFile(file);
  j["results"][2].erase("scene");
  writeText(dir.path / "noscene_results.json", j.dump());
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "noscene_results.json", AnchorFormat::kM3dLayout, opt),
                    Catch::Contains("results[2].scene"));
}

// MiDiffusion's results.pkl (scripts/generate_results.py: a pickled ThreedFrontResults;
// tests/data/upstream/make_midiffusion_results.py writes the fixture). The floor is not
// in it: the preprocessed dataset's <tag>/boxes.npz has it, in the house frame.
TEST_CASE("upstream anchors: MiDiffusion's results.pkl, floors from the dataset's boxes.npz", "[anchors]") {
  const fs::path file = kUpstreamData / "midiffusion_results.pkl";
  const std::string tag0 = "7c2f6d4e-9f15-4ad1-a6ce-1b9a2f1e6c70_SecondBedroom-10851";
  const std::string tag1 = "1b3a0e1c-57aa-4f3f-8b0a-4e1cd0f0a2d3_Bedroom-3320";
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kMiDiffusion),
                    Catch::Contains("0000_SecondBedroom-10851") && Catch::Contains("holds no floor") &&
                        Catch::Contains(tag0 + "/boxes.npz") && Catch::Contains("dataset_dir"));
  CHECK_THROWS_WITH(readUpstreamAnchors(file, AnchorFormat::kAtiss), Catch::Contains("anchor format midiffusion"));
  // The preprocessed rooms: floor meshes in the house frame, their centroids apart.
  ScratchDir dir("midiffusion");
  auto room = [&](const std::string& tag, float cx, float cz, float h) {
    fs::create_directories(dir.path / tag);
    const std::vector<float> v = {cx - h, 0, cz - h, cx + h, 0, cz - h, cx + h, 0, cz + h,
                                  cx - h, 0, cz - h, cx + h, 0, cz + h, cx - h, 0, cz + h};
    writeZip(dir.path / tag / "boxes.npz",
             {{"floor_plan_vertices.npy", npy("<f4", {6, 3}, v)},
              {"floor_plan_faces.npy", npy("<i8", {2, 3}, std::vector<std::int64_t>{0, 1, 2, 3, 4, 5})},
              {"floor_plan_centroid.npy", npy("<f4", {3}, std::vector<float>{cx, 0, cz})}});
  };
  room(tag0, 10.f, -5.f, 2.f);
  room(tag1, -3.f, 7.f, 1.5f);
  UpstreamOptions opt;
  opt.dataset_dir = dir.path;
  const auto out = readUpstreamAnchors(file, AnchorFormat::kMiDiffusion, opt);
  // A scene a layout, named as render_results.py names its pictures; rooms repeat.
  REQUIRE(out.size() == 3);
  CHECK(out[0].scene_id == "0000_SecondBedroom-10851");
  CHECK(out[1].scene_id == "0001_Bedroom-3320");
  CHECK(out[2].scene_id == "0002_SecondBedroom-10851");
  for (const auto& s : out) CHECK(s.room_type == "bedroom");  // the dataset's filter_fn
  // Floors centred as the boxes are: the room frame.
  CHECK(signedArea(out[0].floor) == Approx(16.0));
  for (const auto& p : out[0].floor) CHECK(std::max(std::abs(p.x), std::abs(p.y)) == Approx(2.f));
  CHECK(signedArea(out[1].floor) == Approx(9.0));
  const auto& o = out[0].objects;
  REQUIRE(o.size() == 3);
  CHECK(o[0].category == "double_bed");
  CHECK(o[1].category == "nightstand");
  CHECK(o[2].category == "wardrobe");
  CHECK(o[0].position == glm::vec3(0.1f, 0.45f, -0.4f));
  CHECK(o[0].size == glm::vec3(0.95f, 0.45f, 1.05f));
  CHECK(std::abs(o[2].angle) == Approx(M_PI).epsilon(1e-5));
  REQUIRE(out[1].objects.size() == 1);
  CHECK(out[1].objects[0].category == "single_bed");
  CHECK(out[1].objects[0].angle == Approx(-M_PI / 2).epsilon(1e-5));
  CHECK(out[2].objects.empty());
  // The user's floors win, by scene id or by room id.
  UpstreamOptions user;
  user.floors["Bedroom-3320"] = square(1.f);
  user.floors["0000_SecondBedroom-10851"] = square(3.f);
  user.floor = square(2.5f);
  const auto own = readUpstreamAnchors(file, AnchorFormat::kMiDiffusion, user);
  CHECK(signedArea(own[0].floor) == Approx(36.0));
  CHECK(signedArea(own[1].floor) == Approx(4.0));
  CHECK(signedArea(own[2].floor) == Approx(25.0));  // --room-size for the rest
}

// ATISS and DiffuScene save no box file; their generate scripts hold the boxes as
// `bbox_params_t` ([1, N(+2), C+7]) before rendering, which users np.save.
TEST_CASE("upstream anchors: ATISS / DiffuScene bbox_params_t saved as .npy", "[anchors]") {
  ScratchDir dir("bbox_params");
  auto rows = [](std::size_t c, const std::vector<std::pair<int, std::vector<float>>>& slots) {
    std::vector<float> v;
    for (const auto& [cls, box] : slots) {
      for (std::size_t k = 0; k < c; ++k) v.push_back(static_cast<int>(k) == cls ? 1.f : 0.f);
      v.insert(v.end(), box.begin(), box.end());
    }
    return v;
  };
  const int bed = bedroomIndex("double_bed"), stand = bedroomIndex("nightstand");
  // ATISS: 21 classes + start + end; rows start, bed, nightstand, end.
  const std::vector<float> atiss = rows(23, {{21, {0, 0, 0, 0.1f, 0.1f, 0.1f, 0}},
                                             {bed, {0.5f, 0.3f, -0.2f, 0.9f, 0.3f, 1.0f, 1.5707964f}},
                                             {stand, {1.5f, 0.25f, 1.2f, 0.2f, 0.25f, 0.2f, 0}},
                                             {22, {0, 0, 0, 0.1f, 0.1f, 0.1f, 0}}});
  std::ofstream(dir.path / "atiss.npy", std::ios::binary) << npy("<f4", {1, 4, 30}, atiss);
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  opt.floor = square(2.f);
  const auto a = readUpstreamAnchors(dir.path / "atiss.npy", AnchorFormat::kAtiss, opt);
  REQUIRE(a.size() == 1);
  CHECK(a[0].scene_id == "atiss");
  REQUIRE(a[0].objects.size() == 2);
  CHECK(a[0].objects[0].category == "double_bed");
  CHECK(a[0].objects[0].angle == Approx(M_PI / 2));
  CHECK(a[0].objects[1].position.z == Approx(1.2f));
  // DiffuScene: raw scores over the 21 classes, two scenes.
  std::vector<float> diffu = rows(21, {{bed, {0, 0.3f, 0, 0.9f, 0.3f, 1.f, 0}}, {stand, {1, 0.25f, 1, 0.2f, 0.25f, 0.2f, 0}}});
  diffu.insert(diffu.end(), diffu.begin(), diffu.end());
  std::ofstream(dir.path / "diffu.npy", std::ios::binary) << npy("<f4", {2, 2, 28}, diffu);
  const auto d = readUpstreamAnchors(dir.path / "diffu.npy", AnchorFormat::kAtiss, opt);
  REQUIRE(d.size() == 2);
  CHECK(d[1].scene_id == "diffu_1");
  CHECK(d[1].objects.size() == 2);
  // Another shape, or another format, names what it expects.
  std::ofstream(dir.path / "flat.npy", std::ios::binary) << npy("<f4", {4}, std::vector<float>{1, 2, 3, 4});
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "flat.npy", AnchorFormat::kAtiss, opt),
                    Catch::Contains("bbox_params_t") && Catch::Contains("[4]"));
  CHECK_THROWS_WITH(readUpstreamAnchors(dir.path / "atiss.npy", AnchorFormat::kPhyScene, opt),
                    Catch::Contains("anchor format atiss"));
}
