// A change to placement shows in the suite: the example bedroom and shelf of data/examples,
// crowded (every anchor moved a quarter of the way to the scene's centre in x/z and grown
// by a tenth, so that they overlap and every placement pass has work), each object taking
// its anchor's box (`--generator anchor-box`, so no model numerics are involved),
// retrieved from the installed Sweet Home 3D catalogs and placed, must give the
// objects.json recorded in tests/data/golden/ exactly (provenance and the CAD folder's
// absolute paths aside). A deliberate change to placement records the new files with
//   VOXSCENE_UPDATE_GOLDEN=1 build/tests/voxscene_tests "[golden]"
// and the diff of the golden files then shows what it changed.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>

#include <glm/glm.hpp>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const std::string kSource = VOXSCENE_SOURCE_DIR;

// objects.json without what differs between machines and runs: the provenance (paths,
// version), the CAD folder in each asset's path and the folder of the structure's mesh.
std::string normalised(const fs::path& objects_json) {
  Json j = readJsonFile(objects_json);
  j.erase("provenance");
  for (auto& o : j.at("objects"))
    if (o.contains("asset")) o["asset"]["path"] = o["asset"]["model_id"];
  for (auto& st : j.at("structure"))
    if (st.contains("mesh")) st["mesh"] = fs::path(st["mesh"].get<std::string>()).filename().string();
  return j.dump(1) + "\n";
}

// The example's anchors crowded as said above, written to `out`.
void writeCrowded(const fs::path& example, const fs::path& out) {
  Json a = readJsonFile(example);
  for (Json& scene : a.at("scenes")) {
    glm::vec2 centre(0.f);
    for (const Json& o : scene.at("objects")) centre += glm::vec2(o["position"][0], o["position"][2]);
    centre /= static_cast<float>(scene.at("objects").size());
    for (Json& o : scene.at("objects")) {
      o["position"][0] = o["position"][0].get<float>() * 0.75f + 0.25f * centre.x;
      o["position"][2] = o["position"][2].get<float>() * 0.75f + 0.25f * centre.y;
      for (Json& v : o["size"]) v = v.get<float>() * 1.1f;
    }
  }
  writeJsonFileAtomic(out, a);
}

}  // namespace

TEST_CASE("placement golden: the example bedroom and shelf place exactly as recorded", "[cli][golden]") {
  ScratchDir tmp("placement_golden");
  // The real catalogs, imported once into the suite's cache (tests/test_environment.cpp).
  const fs::path cad = fs::path(VOXSCENE_BUILD_DIR) / "test-cache" / "sh3d-cad";
  const bool update = std::getenv("VOXSCENE_UPDATE_GOLDEN") != nullptr;
  for (const std::string example : {"bedroom", "shelf"}) {
    CAPTURE(example);
    const fs::path out = tmp.path / example, anchors = tmp.path / (example + ".json");
    writeCrowded(kSource + "/data/examples/" + example + ".json", anchors);
    if (example == "shelf") fs::copy_file(kSource + "/data/examples/shelf_body.obj", tmp.path / "shelf_body.obj");
    const CliResult r = runVoxscene("--threads 1 generate --generator anchor-box --no-views --cad " + cad.string() +
                                    " --anchors " + anchors.string() + " --out " + out.string());
    INFO(r.output);
    REQUIRE(r.code == 0);
    std::vector<fs::path> scenes;
    for (const auto& e : fs::directory_iterator(out))
      if (e.is_directory()) scenes.push_back(e.path());
    REQUIRE(scenes.size() == 1);
    const std::string now = normalised(scenes[0] / "objects.json");
    const fs::path golden = fs::path(VOXSCENE_TEST_DATA) / "golden" / (example + "_objects.json");
    if (update) {
      std::ofstream(golden) << now;
      WARN("recorded " << golden.string());
      continue;
    }
    REQUIRE(fs::is_regular_file(golden));
    const bool same = now == readFileBytes(golden);
    if (!same) {
      const fs::path got = fs::path(VOXSCENE_BUILD_DIR) / "test-tmp" / (example + "_objects.now.json");
      std::ofstream(got) << now;
      FAIL("placement changed: diff " << golden.string() << " " << got.string()
                                      << " (record it with VOXSCENE_UPDATE_GOLDEN=1 if meant)");
    }
  }
}
