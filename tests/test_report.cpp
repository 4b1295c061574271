// `voxscene report`: the HTML page over result folders, opened in headless Chromium
// (Debian's `chromium`; the browser part is skipped with a message where it is missing).
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_cli_run.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/scene_export.h"
#include "voxscene/report/html_report.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// A result folder with `n` placed cubes (a retrieved asset each) and its scene.glb.
void writeCubeResult(const fs::path& dir, const std::string& id, int n) {
  fs::create_directories(dir);
  writeObj(dir / "cube.obj", testmesh::box({-0.5f, 0.f, -0.5f}, {0.5f, 1.f, 0.5f}));
  ResultScene s;
  s.scene_id = id;
  s.room_type = "bedroom";
  s.floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
  for (int i = 0; i < n; ++i) {
    ResultObject o;
    o.index = i;
    o.category = i % 2 ? "wardrobe" : "nightstand";
    o.anchor.position = glm::vec3(-1.2f + 1.2f * i, 0.5f, 0.3f * i);
    o.anchor.size = glm::vec3(0.5f);
    o.voxels = 10;
    o.box = o.anchor;
    o.asset = ResultAsset{"cube", "cube.obj", 0.9f};
    glm::mat4 m(1.f);
    m[3] = glm::vec4(o.anchor.position.x, 0.f, o.anchor.position.z, 1.f);
    o.matrix = m;
    s.objects.push_back(o);
  }
  ResultObject lamp;
  lamp.index = n;
  lamp.category = "floor_lamp";
  lamp.anchor.size = glm::vec3(0.1f, 0.6f, 0.1f);
  lamp.status = ResultStatus::kRejected;
  lamp.reason = "object_list[2]: category 'floor_lamp' has no bedroom class";
  lamp.voxels = 0;
  s.objects.push_back(lamp);
  writeResultObjects(dir / "objects.json", s);
  exportSceneGlb(dir);
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("report: every scene in the table, its renders, and a viewer that draws it in Chromium", "[report]") {
  ScratchDir tmp("report");
  writeCubeResult(tmp.path / "results" / "room-a", "room-a", 2);
  writeCubeResult(tmp.path / "results" / "nested" / "room-b", "room-b", 3);  // one level deeper, as demo writes
  ReportOptions opt;
  opt.results = tmp.path / "results";
  opt.out = tmp.path / "report";
  opt.image_size = 96;
  opt.three = fs::path(VOXSCENE_SOURCE_DIR) / "data" / "web" / "three";
  INFO("three.js: " << opt.three.string() << " (scripts/setup.sh installs it from npm)");
  REQUIRE(fs::is_regular_file(opt.three / "three.min.js"));
  const ReportResult r = writeHtmlReport(opt);
  CHECK(r.scenes == 2);
  CHECK(r.with_viewer == 2);
  CHECK(r.metrics_failed == 0);
  const std::string html = readText(opt.out / "index.html");
  for (const char* id : {"room-a", "room-b"}) CHECK_THAT(html, Catch::Contains(std::string(">") + id + "</a>"));
  for (const char* f : {"0_anchors.png", "0_result.png", "0_persp.png", "0_glb.js", "1_glb.js"})
    CHECK(fs::file_size(opt.out / "scenes" / f) > 100);
  CHECK(fs::is_regular_file(opt.out / "three" / "GLTFLoader.js"));
  CHECK_THAT(html, Catch::Contains("<td>3</td><td>2</td><td>0</td><td>1</td>"));  // room-a: 3 objects, 1 rejected

  // No result folder: one error naming the folder; the old report stays.
  ReportOptions none = opt;
  none.results = tmp.path / "report" / "three";
  CHECK_THROWS_WITH(writeHtmlReport(none), Catch::Contains("no result folder"));
  CHECK(fs::is_regular_file(opt.out / "index.html"));

  if (std::system("command -v chromium > /dev/null 2>&1") != 0) {
    WARN("report: the browser check is skipped: Debian's chromium is not installed");
    return;
  }
  const std::string browser = "cd " + tmp.path.string() +
                              " && timeout 120 chromium --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
                              "--use-angle=swiftshader --virtual-time-budget=10000 --window-size=1000,1400 ";
  const std::string url = "file://" + (opt.out / "index.html").string();
  const std::string dom = runCommand(browser + "--dump-dom " + url + " 2>/dev/null").output;
  INFO(dom.substr(0, 2000));
  std::smatch m;
  REQUIRE(std::regex_search(dom, m, std::regex("data-viewer-pixels=\"([0-9]+)\"")));
  // The viewer canvas is 720 x 420: the scene covers a good part of it.
  CHECK(std::stoi(m[1]) > 5000);
  CHECK_THAT(dom, !Catch::Contains("data-viewer-error"));
  CHECK_THAT(dom, Catch::Contains("data-scene=\"0\"") && Catch::Contains("data-scene=\"1\""));
  (void)runCommand(browser + "--screenshot=" + (tmp.path / "report.png").string() + " " + url);
  CHECK(fs::file_size(tmp.path / "report.png") > 10000);
}
