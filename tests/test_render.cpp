// Renderer: analytic pixel counts on tiny scenes, voxel cubes, the front view,
// determinism, PNG round trips and bad input.
#include <catch2/catch.hpp>

#include <filesystem>
#include <cstdio>
#include <fstream>

#include "test_cli_run.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/render/render_input.h"
#include "voxscene/render/renderer.h"
#include "voxscene/voxel/vdb_io.h"

namespace fs = std::filesystem;
using namespace voxscene;

namespace {

// A palette with a few known colours (independent of configs/palette.json).
Palette testPalette() {
  return Palette::fromJson(Json::parse(R"({"background": "#000000", "floor": "#FFFFFF", "structure": "#404040",
      "fallback": "#9E9E9E", "classes": {"double_bed": "#FF0000", "nightstand": "#00FF00",
      "largeshelf": "#7A8285", "cup": "#3B7DF2", "wardrobe": "#0000FF"}})"),
                           "test palette");
}

RenderOptions testOptions(int size, float margin) {
  RenderOptions o;
  o.width = o.height = size;
  o.margin = margin;
  o.palette = testPalette();
  return o;
}

const Rgb8 kRed(255, 0, 0), kGreen(0, 255, 0), kBlue(0, 0, 255), kWhite(255), kBlack(0), kGrey(0x9E);

// A unit cube standing on the floor [-1, 1]^2, x in [x0, x0 + 1], z in [-0.5, 0.5].
RenderScene cubeOnFloor(float x0 = -0.5f) {
  RenderScene s;
  s.floor = {{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}};
  s.height = 2.f;
  s.addMesh(testmesh::box({x0, 0.f, -0.5f}, {x0 + 1.f, 1.f, 0.5f}), "double_bed");
  return s;
}

}  // namespace

TEST_CASE("top view of a unit cube on a floor: exact pixel counts", "[render]") {
  // 40 px over 2 m + 2 * 0.25 m margin: 1/16 m a pixel; pixel centres never on an edge.
  const RenderOptions opt = testOptions(40, 0.125f);
  const Image img = renderTop(cubeOnFloor(), opt);
  REQUIRE(img.width == 40);
  REQUIRE(img.height == 40);
  CHECK(img.count(kRed) == 16 * 16);
  CHECK(img.count(kWhite) == 32 * 32 - 16 * 16);
  CHECK(img.count(kBlack) == 40 * 40 - 32 * 32);
  // Orientation: image right = +X, image down = +Z. The cube at x in [0, 1] fills
  // columns 20..35 and rows 12..27.
  const Image right = renderTop(cubeOnFloor(0.f), opt);
  CHECK(right.count(kRed) == 256);
  CHECK(right.at(20, 12) == kRed);
  CHECK(right.at(35, 27) == kRed);
  CHECK(right.at(19, 20) == kWhite);
  CHECK(right.at(36, 20) == kBlack);  // x = 1.03: beyond the floor
  CHECK(right.at(2, 2) == kBlack);
}

TEST_CASE("top view: the first hit from above wins, floor polygon shapes the floor", "[render]") {
  RenderScene s;
  // L-shaped floor: the square [0,2]^2 minus [1,2]x[1,2].
  s.floor = {{0.f, 0.f}, {2.f, 0.f}, {2.f, 1.f}, {1.f, 1.f}, {1.f, 2.f}, {0.f, 2.f}};
  // A low nightstand under a taller wardrobe footprint: only the top one is seen.
  s.addMesh(testmesh::box({0.f, 0.f, 0.f}, {0.5f, 0.4f, 0.5f}), "nightstand");
  s.addMesh(testmesh::box({0.f, 0.5f, 0.f}, {0.5f, 2.f, 0.25f}), "wardrobe");
  const Image img = renderTop(s, testOptions(32, 0.f));  // 1/16 m a pixel
  CHECK(img.count(kBlue) == 8 * 4);
  CHECK(img.count(kGreen) == 8 * 8 - 8 * 4);
  CHECK(img.count(kWhite) == 3 * 16 * 16 - 8 * 8);
  CHECK(img.count(kBlack) == 16 * 16);
}

TEST_CASE("a voxel grid with one voxel renders one square", "[render]") {
  InstanceGrid grid(Lattice{0.25f, glm::vec3(0.f)}, glm::ivec3(0), glm::ivec3(4));
  grid.class_names = {"nightstand", "structure"};
  grid.set({1, 0, 2}, 1, 0);
  RenderScene s = renderSceneFromGrid(grid);
  CHECK(s.triangleCount() == 12);
  // No floor: the view is the voxel's square grown by 0.5 on every side -> 0.5 m over
  // 32 px, the voxel 16 x 16 px in the middle.
  const Image img = renderTop(s, testOptions(32, 0.5f));
  CHECK(img.count(kGreen) == 16 * 16);
  CHECK(img.at(8, 8) == kGreen);
  CHECK(img.at(23, 23) == kGreen);
  CHECK(img.at(7, 8) == kBlack);
  CHECK(img.at(24, 23) == kBlack);

  // Room structure voxels are skipped unless asked for; touching faces are not drawn.
  grid.set({2, 0, 2}, InstanceGrid::kStructure, 1);
  CHECK(renderSceneFromGrid(grid).triangleCount() == 12);
  GridRenderOptions all;
  all.skip_room_structure = false;
  CHECK(renderSceneFromGrid(grid, all).triangleCount() == 20);
  const Image both = renderTop(renderSceneFromGrid(grid, all), testOptions(32, 0.f));
  // The two voxels span 0.5 m x 0.25 m: the square view is 0.5 m, each voxel 16 x 16 px.
  CHECK(both.count(kGreen) == 16 * 16);
  CHECK(both.count(Rgb8(0x40)) == 16 * 16);
}

TEST_CASE("front view of a shelf board sees the board and hides what is behind it", "[render]") {
  RenderScene s;
  s.addMesh(testmesh::box({-0.5f, 0.f, -0.02f}, {0.5f, 1.f, 0.f}), "largeshelf");
  s.addMesh(testmesh::box({-0.2f, 0.2f, -0.3f}, {0.2f, 0.6f, -0.1f}), "wardrobe");  // behind it
  s.addMesh(testmesh::box({-0.25f, 0.5f, 0.f}, {0.25f, 0.75f, 0.1f}), "cup");       // in front of it
  // 1 m + 2 * 0.25 m over 48 px: 1/32 m a pixel; board 32 x 32 px, cup 16 x 8 px.
  const Image img = renderFront(s, testOptions(48, 0.25f));
  CHECK(img.count(Rgb8(0x3B, 0x7D, 0xF2)) == 16 * 8);
  CHECK(img.count(Rgb8(0x7A, 0x82, 0x85)) == 32 * 32 - 16 * 8);
  CHECK(img.count(kBlue) == 0);
  // Up is +Y: the cup (y in [0.5, 0.75]) is in rows 16..23 (row 0 = y 1.25).
  CHECK(img.at(24, 16) == Rgb8(0x3B, 0x7D, 0xF2));
  CHECK(img.at(24, 23) == Rgb8(0x3B, 0x7D, 0xF2));
  CHECK(img.at(24, 24) == Rgb8(0x7A, 0x82, 0x85));

  // A wide scene: the window starts at its bottom (margin 0), not centred on it.
  RenderScene wide;
  wide.addMesh(testmesh::box({-1.f, 0.f, -0.1f}, {1.f, 0.5f, 0.f}), "largeshelf");
  const Image wi = renderFront(wide, testOptions(32, 0.f));  // 2 m over 32 px
  CHECK(wi.count(Rgb8(0x7A, 0x82, 0x85)) == 32 * 8);
  CHECK(wi.at(0, 31) == Rgb8(0x7A, 0x82, 0x85));
  CHECK(wi.at(0, 24) == Rgb8(0x7A, 0x82, 0x85));
  CHECK(wi.at(0, 23) == kBlack);
}

TEST_CASE("renders are deterministic and independent of the thread count", "[render]") {
  const RenderScene s = cubeOnFloor();
  for (RenderView v : {RenderView::kTop, RenderView::kFront, RenderView::kPersp}) {
    RenderOptions a = testOptions(48, 0.05f), b = a;
    a.threads = 1;
    b.threads = 2;
    const Image ia = render(s, v, a), ib = render(s, v, b), ic = render(s, v, b);
    CHECK(ia == ib);
    CHECK(ib == ic);
  }
  ScratchDir scratch("render_determinism");
  const fs::path& d = scratch.path;
  const Image img = renderPersp(s, testOptions(32, 0.05f));
  writePng(d / "a.png", img);
  writePng(d / "b.png", renderPersp(s, testOptions(32, 0.05f)));
  CHECK(readFileBytes(d / "a.png") == readFileBytes(d / "b.png"));
}

TEST_CASE("persp view shades the cube and the floor", "[render]") {
  RenderOptions opt = testOptions(48, 0.05f);
  const Image img = renderPersp(cubeOnFloor(), opt);
  std::size_t reddish = 0, background = img.count(kBlack);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb8 c = img.at(x, y);
      reddish += c.r > 2 * c.g + 10 && c.g == c.b;  // diffuse 0.8 grey cube would not be red
    }
  CHECK(reddish == 0);  // non-semantic: the mesh's (default grey) colour
  CHECK(background < static_cast<std::size_t>(img.width * img.height));
  opt.semantic = true;
  const Image sem = renderPersp(cubeOnFloor(), opt);
  reddish = 0;
  for (int y = 0; y < sem.height; ++y)
    for (int x = 0; x < sem.width; ++x) {
      const Rgb8 c = sem.at(x, y);
      reddish += c.r > 40 && c.g == 0 && c.b == 0;
    }
  CHECK(reddish > 100);
}

TEST_CASE("PNG round trip through OpenImageIO", "[render]") {
  Image img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) img.set(x, y, Rgb8(x * 30, y * 50, (x * y * 17) % 256));
  ScratchDir scratch("render_png");
  const fs::path& d = scratch.path;
  writePng(d / "img.png", img);
  const Image back = readImage(d / "img.png");
  CHECK(back == img);
  // No temporary file left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  CHECK(files == 1);
  CHECK_THROWS_AS(readImage(d / "missing.png"), IoError);
  CHECK_THROWS_AS(writePng(d / "empty.png", Image()), IoError);
}

TEST_CASE("render: bad input is an error, an unknown class is drawn grey", "[render]") {
  ScratchDir scratch("render_bad_input");
  RenderScene s;
  s.addMesh(testmesh::box({0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}), "no_such_class");
  const Image img = renderTop(s, testOptions(16, 0.f));
  CHECK(img.count(kGrey) == 16 * 16);

  CHECK_THROWS_AS(detectRenderInput(scratch.path / "nonexistent" / "house.json"), IoError);
  CHECK_THROWS_AS(renderSceneFromResult(scratch.path / "nonexistent" / "folder"), IoError);
  CHECK_THROWS_AS(parseRenderView("side"), ConfigError);
  RenderOptions bad = testOptions(0, 0.f);
  CHECK_THROWS_AS(renderTop(s, bad), ConfigError);
  CHECK_THROWS_AS(Palette::fromJson(Json::parse(R"({"background": "#12345", "floor": "#FFFFFF",
      "structure": "#000000", "fallback": "#999999", "classes": {}})"), "p"), ConfigError);
  CHECK_THROWS_AS(Palette::fromJson(Json::parse(R"({"background": "#123456", "floor": "#FFFFFF",
      "structure": "#000000", "fallback": "#999999", "classes": {}, "colour": 1})"), "p"), ConfigError);
  // A 3D-FRONT house needs the model folder and the room type.
  RenderInputOptions in;
  CHECK_THROWS_AS(loadRenderScenes(fs::path(VOXSCENE_TEST_DATA) / "front_tiny/house.json", in), ConfigError);
}

TEST_CASE("the palette colours every class of every vocabulary, shelf colours as in the paper", "[render]") {
  const Palette p = Palette::load();
  for (const char* rt : {"bedroom", "livingroom", "diningroom", "library", "shelf"}) {
    const ClassTable table = ClassTable::load(rt);
    for (const auto& c : table.classes()) {
      INFO(rt << ": " << c);
      CHECK(p.has(c));
    }
  }
  CHECK(toHex(p.colour("largeshelf")) == "#7A8285");
  CHECK(toHex(p.colour("bookcolumn")) == "#FABD2E");
  CHECK(toHex(p.colour("natureshelftrinkets")) == "#B28040");
  CHECK(toHex(p.colour("wineglass")) == "#6BCCEB");
  // Distinct colours: a class is told by its colour alone.
  std::set<std::string> seen = {toHex(p.background()), toHex(p.floor()), toHex(p.structure()), toHex(p.fallback())};
  for (const auto& [name, c] : p.classes()) {
    INFO(name);
    CHECK(seen.insert(toHex(c)).second);
  }
}

TEST_CASE("render the 3D-FRONT fixture: its bedroom from above", "[render]") {
  RenderInputOptions in;
  in.future = fs::path(VOXSCENE_TEST_DATA) / "front_tiny/future";
  in.room_type = "bedroom";
  const auto scenes = loadRenderScenes(fs::path(VOXSCENE_TEST_DATA) / "front_tiny/house.json", in);
  REQUIRE(scenes.size() == 1);
  RenderOptions opt = testOptions(64, 0.05f);
  const Image img = renderTop(scenes[0], opt);
  CHECK(img.count(kRed) > 100);  // the double bed
  CHECK(img.count(kWhite) > 100);
  in.room = 3;
  CHECK_THROWS_AS(loadRenderScenes(fs::path(VOXSCENE_TEST_DATA) / "front_tiny/house.json", in), ConfigError);
}

TEST_CASE("render a result folder: assets through their matrix, boxes for the rest", "[render]") {
  ScratchDir scratch("render_result");
  const fs::path& d = scratch.path;
  // A 1 m cube OBJ centred at the origin, bottom at -0.5.
  {
    std::ofstream f(d / "cube.obj");
    f << "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
         "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
  }
  ResultScene rs;
  rs.scene_id = "Bedroom-1";
  rs.room_type = "bedroom";
  rs.floor = {{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}};
  ResultObject bed;
  bed.index = 0;
  bed.category = "double_bed";
  bed.anchor.position = {0.5f, 0.5f, 0.f};
  bed.anchor.size = {0.5f, 0.5f, 0.5f};
  bed.asset = ResultAsset{"cube", "cube.obj", 0.9f};
  glm::mat4 m(1.f);
  m[3] = glm::vec4(0.5f, 0.5f, 0.f, 1.f);  // x in [0, 1]
  bed.matrix = m;
  ResultObject stand;
  stand.index = 1;
  stand.category = "nightstand";
  stand.anchor.position = {-0.75f, 0.25f, -0.75f};
  stand.anchor.size = {0.25f, 0.25f, 0.25f};
  ResultObject gone = stand;
  gone.index = 2;
  gone.status = ResultStatus::kEmpty;
  gone.reason = "no voxel survived";
  gone.anchor.position = {-0.75f, 0.25f, 0.75f};
  rs.objects = {bed, stand, gone};
  writeResultObjects(d, rs);
  REQUIRE(detectRenderInput(d) == RenderInputKind::kResultFolder);
  const auto scenes = loadRenderScenes(d, {});
  REQUIRE(scenes.size() == 1);
  const Image img = renderTop(scenes[0], testOptions(40, 0.125f));
  CHECK(img.count(kRed) == 16 * 16);
  CHECK(img.count(kGreen) == 8 * 8);  // the placed nightstand's anchor box; the empty one is skipped
  CHECK(img.at(25, 20) == kRed);
  ResultRenderOptions no_boxes;
  no_boxes.boxes_for_missing_assets = false;
  CHECK(renderTop(renderSceneFromResult(d, no_boxes), testOptions(40, 0.125f)).count(kGreen) == 0);
}

namespace {


}  // namespace

TEST_CASE("voxscene render: the fixture house, a voxel grid, bad input", "[render][cli]") {
  ScratchDir scratch("render_cli");
  const fs::path& d = scratch.path;
  const std::string data = VOXSCENE_TEST_DATA;
  const std::string house = data + "/front_tiny/house.json --future " + data + "/front_tiny/future";
  CliResult r = runVoxscene("render " + house + " --room-type bedroom --view top --size 64 --out " + (d / "top.png").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("\"view\":\"top\"") != std::string::npos);
  const Image img = readImage(d / "top.png");
  CHECK(img.width == 64);
  CHECK(img.count(Palette::load().colour("double_bed")) > 50);

  // A grid file is recognised as one (through the library: each CLI run costs seconds).
  InstanceGrid grid(Lattice{0.1f, glm::vec3(0.f)}, glm::ivec3(0), glm::ivec3(4));
  grid.class_names = {"nightstand", "structure"};
  grid.set({1, 1, 1}, 1, 0);
  writeInstanceGridVdb(d / "grid.vdb", grid);
  CHECK(detectRenderInput(d / "grid.vdb") == RenderInputKind::kVoxelGrid);
  CHECK(detectRenderInput(d) == RenderInputKind::kVoxelGrid);
  const auto scenes = loadRenderScenes(d / "grid.vdb", {});
  REQUIRE(scenes.size() == 1);
  CHECK(scenes[0].triangleCount() == 12);
  // A folder of inputs expands to them, sorted; an input folder stays itself.
  fs::create_directories(d / "many/b");
  fs::create_directories(d / "many/a");
  fs::create_directories(d / "many/not_an_input");
  fs::copy_file(d / "grid.vdb", d / "many/b/grid.vdb");
  fs::copy_file(d / "grid.vdb", d / "many/a/layout.vdb");
  CHECK(expandRenderInputs(d / "many") == std::vector<fs::path>{d / "many/a", d / "many/b"});
  CHECK(expandRenderInputs(d / "many/a") == std::vector<fs::path>{d / "many/a"});

  // Bad input: one line naming the problem, non-zero exit, no output file.
  r = runVoxscene("render " + house + " --view top --out " + (d / "x.png").string());
  CHECK(r.code != 0);
  CHECK(r.output.find("--room-type") != std::string::npos);  // the flag the user gives
  CHECK_FALSE(fs::exists(d / "x.png"));
}

TEST_CASE("render an anchors file: one scene each, anchors as boxes", "[render]") {
  ScratchDir scratch("render_anchors");
  const fs::path& d = scratch.path;
  AnchorScene a;
  a.scene_id = "Bedroom-7";
  a.room_type = "bedroom";
  a.floor = {{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}};
  a.objects.push_back(Box{{0.5f, 0.5f, 0.f}, {0.5f, 0.5f, 0.5f}, 0.f, "double_bed"});
  AnchorScene b = a;
  b.scene_id = "Bedroom-8";
  b.objects[0].category = "nightstand";
  writeAnchors(d / "anchors.json", {a, b});
  REQUIRE(detectRenderInput(d / "anchors.json") == RenderInputKind::kAnchors);
  const auto scenes = loadRenderScenes(d / "anchors.json", {});
  REQUIRE(scenes.size() == 2);
  CHECK(scenes[1].scene_id == "Bedroom-8");
  CHECK(renderTop(scenes[0], testOptions(40, 0.125f)).count(kRed) == 16 * 16);
  RenderInputOptions one;
  one.room = 1;
  const auto only = loadRenderScenes(d / "anchors.json", one);
  REQUIRE(only.size() == 1);
  CHECK(renderTop(only[0], testOptions(40, 0.125f)).count(kGreen) == 16 * 16);
}
