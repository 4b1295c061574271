// The default CAD database of `generate`: found or imported once, indexed once into the
// cache and reused; without one, one line naming what to install. And `generate` with no
// --retrieve finishing a scene from it (scene.glb, persp.png), --no-retrieve voxels only.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/gltf_io.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/retrieve/cad_database.h"
#include "voxscene/retrieve/retriever.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const std::string kSource = VOXSCENE_SOURCE_DIR;
const fs::path kFixtureCad = fs::path(VOXSCENE_TEST_DATA) / "front_tiny" / "future";

std::string thrownBy(const CadDatabaseOptions& opt) {
  try {
    ensureCadFolder(opt);
  } catch (const ConfigError& e) {
    return e.what();
  }
  FAIL("no ConfigError");
  return "";
}

}  // namespace

TEST_CASE("CAD database: no folder and no catalog is one line naming what to install", "[cad]") {
  ScratchDir tmp("cad_missing");
  CadDatabaseOptions opt;
  opt.shipped = tmp.path / "data" / "cad";
  opt.cache = tmp.path / "cache";
  opt.catalogs = tmp.path / "no-catalogs";
  fs::create_directories(tmp.path / "data");
  const char* saved = std::getenv("VOXSCENE_CAD");  // the suite's default names the fixture
  const std::string keep = saved ? saved : "";
  unsetenv("VOXSCENE_CAD");
  const std::string msg = thrownBy(opt);
  if (saved) setenv("VOXSCENE_CAD", keep.c_str(), 1);
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 0);
  CHECK_THAT(msg, Catch::Contains("install sweethome3d-furniture") && Catch::Contains("--no-retrieve") &&
                      Catch::Contains(opt.catalogs.string()));
  CHECK_FALSE(fs::exists(opt.shipped));

  // A named folder that is something else is refused, not imported into.
  fs::create_directories(tmp.path / "photos");
  std::ofstream(tmp.path / "photos" / "a.jpg") << "x";
  opt.cad = tmp.path / "photos";
  CHECK_THAT(thrownBy(opt), Catch::Contains("photos") && Catch::Contains("no model_info.json"));
  CHECK(fs::exists(tmp.path / "photos" / "a.jpg"));
}

TEST_CASE("CAD database: a named folder is indexed once into the cache, again when it changes", "[cad]") {
  ScratchDir tmp("cad_index");
  fs::copy(kFixtureCad, tmp.path / "cad", fs::copy_options::recursive);
  CadDatabaseOptions opt;
  opt.cad = tmp.path / "cad";
  opt.cache = tmp.path / "cache";
  opt.threads = 1;
  const ProjectConfig cfg = loadConfig(configsDir() / "room_cpu.json");
  REQUIRE(ensureCadFolder(opt) == opt.cad);
  fs::path index;
  (void)loadCadIndex(opt.cad, cfg, opt, &index);
  CHECK(index == cadIndexPath(opt.cad, cfg, opt));
  CHECK(index.parent_path() == opt.cache / "index");
  REQUIRE(fs::is_regular_file(index));
  const auto built = fs::last_write_time(index);
  fs::path again;
  CHECK(loadCadIndex(opt.cad, cfg, opt, &again).assets().size() == 3);
  CHECK(again == index);
  CHECK(fs::last_write_time(index) == built);  // reused
  // Another folder of the same name keeps its own index.
  CHECK(cadIndexPath(tmp.path / "other" / "cad", cfg, opt) != index);
  // One model fewer: the index is stale and rebuilt.
  Json info = readJsonFile(opt.cad / "model_info.json");
  info.erase(info.size() - 1);
  writeJsonFileAtomic(opt.cad / "model_info.json", info);
  fs::last_write_time(index, built - std::chrono::seconds(10));
  CHECK(loadCadIndex(opt.cad, cfg, opt).assets().size() == 3);
  CHECK(fs::last_write_time(index) != built - std::chrono::seconds(10));
}

TEST_CASE("a retrieval's record names every option and those not at their default", "[cad][retrieve]") {
  RetrieveOptions opt;
  const Json plain = retrieveOptionsRecord(opt);
  CHECK(plain.at("non_default") == Json::array());
  CHECK(plain.at("options").at("settle") == true);
  CHECK(plain.at("options").at("anchor_starts") == "auto");
  opt.settle = false;
  opt.anchor_starts = AnchorStartMode::kAnchors;
  const Json ablation = retrieveOptionsRecord(opt);
  CHECK(ablation.at("non_default") == Json{"anchor_starts", "settle"});
  CHECK(ablation.at("options").at("anchor_starts") == "anchors");
  CHECK(ablation != plain);
}

TEST_CASE("generate with no --retrieve finishes the scene from the default CAD database", "[cad][cli]") {
  ScratchDir tmp("cad_generate");
  const std::string scene = "synth-bedroom-s1-00741_Bedroom-741";
  const std::string env = "XDG_CACHE_HOME=" + (tmp.path / "cache").string() + " VOXSCENE_CAD=" + kFixtureCad.string() + " ";
  const std::string gen = env + VOXSCENE_BINARY + " --threads 1 generate --steps 2 --anchors " + kSource +
                          "/data/examples/bedroom.json --out ";
  const CliResult r = runCommand(gen + (tmp.path / "full").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(fs::path(lastJsonLine(r).at("index").get<std::string>()).parent_path() == tmp.path / "cache" / "voxscene" / "index");
  const fs::path dir = tmp.path / "full" / scene;
  const std::vector<GltfNode> nodes = readGltf(dir / "scene.glb");
  CHECK(std::count_if(nodes.begin(), nodes.end(), [](const GltfNode& n) { return !n.mesh.triangles.empty(); }) >= 2);
  CHECK(fs::file_size(dir / "persp.png") > 1000);
  const ManifestCheck m = verifyResultManifest(dir);
  CHECK(m.ok);
  CHECK(m.stages == std::vector<std::string>{kStageGenerated, kStageRendered, kStageRetrieved, kStageViews});
  // The folder says how it was made: generate's settings and model digest, retrieval's options.
  const Json made = readJsonFile(dir / "objects.json").at("provenance");
  CHECK(made.at("generate").at("generator") == "ldm");
  CHECK(made.at("generate").at("steps") == 2);
  CHECK(made.at("generate").at("model").at("ldm_sha256").get<std::string>().size() == 64);
  CHECK(made.at("retrieve").at("non_default") == Json::array());
  CHECK(made.at("retrieve").at("index").at("cad") == kFixtureCad.string());
  // Where to look, on stderr: the scene file and the report command.
  CHECK_THAT(r.output, Catch::Contains("scene.glb") && Catch::Contains("report " + (tmp.path / "full").string()));

  const CliResult voxels = runCommand(gen + (tmp.path / "voxels").string() + " --no-retrieve");
  INFO(voxels.output);
  REQUIRE(voxels.code == 0);
  CHECK(fs::is_regular_file(tmp.path / "voxels" / scene / "layout.vdb"));
  CHECK_FALSE(fs::exists(tmp.path / "voxels" / scene / "scene.glb"));
  CHECK_FALSE(fs::exists(tmp.path / "voxels" / scene / "persp.png"));
  CHECK(lastJsonLine(voxels).at("index") == "");

  const CliResult both = runCommand(gen + (tmp.path / "both").string() + " --no-retrieve --cad " + kFixtureCad.string());
  CHECK(both.code == 1);
  CHECK_THAT(both.output, Catch::Contains("excludes"));
}

TEST_CASE("placement options from the config file's placement section, a flag given winning", "[cad][retrieve]") {
  RetrieveOptions opt;
  const Json section = {{"settle", false}, {"settle_max_move", 0.2}, {"anchor_starts", "solved"}};
  applyPlacementConfig(section, "cfg.json: placement", {"settle_max_move"}, opt);
  CHECK_FALSE(opt.settle);
  CHECK(opt.anchor_starts == AnchorStartMode::kSolved);
  CHECK(opt.settle_max_move == RetrieveOptions{}.settle_max_move);  // kept: a flag set it
  CHECK_THROWS_WITH(applyPlacementConfig(Json{{"setle", false}}, "cfg.json: placement", {}, opt),
                    Catch::Contains("cfg.json: placement") && Catch::Contains("unknown key 'setle'"));
  CHECK_THROWS_WITH(applyPlacementConfig(Json{{"settle", "no"}}, "cfg.json: placement", {}, opt),
                    Catch::Contains("placement.settle") && Catch::Contains("true or false"));
  CHECK_THROWS_WITH(applyPlacementConfig(Json{{"anchor_starts", "somewhere"}}, "cfg.json: placement", {}, opt),
                    Catch::Contains("placement.anchor_starts"));
}

TEST_CASE("generate takes placement from --config, records it, and a flag overrides it", "[cad][cli]") {
  ScratchDir tmp("cad_placement_config");
  writeJsonFileAtomic(tmp.path / "cfg.json", Json{{"placement", {{"settle", false}, {"settle_max_turn_deg", 5}}}});
  const std::string env = "XDG_CACHE_HOME=" + (tmp.path / "cache").string() + " VOXSCENE_CAD=" + kFixtureCad.string() + " ";
  auto run = [&](const std::string& out, const std::string& flags) {
    const CliResult r = runCommand(env + VOXSCENE_BINARY + " --quiet --threads 1 --config " +
                                   (tmp.path / "cfg.json").string() + " generate --steps 2 --no-views --anchors " +
                                   kSource + "/data/examples/bedroom.json --out " + (tmp.path / out).string() + " " +
                                   flags);
    INFO(r.output);
    REQUIRE(r.code == 0);
    for (const auto& e : fs::directory_iterator(tmp.path / out))
      if (e.is_directory()) return readJsonFile(e.path() / "objects.json").at("provenance").at("retrieve");
    FAIL("no result folder");
    return Json();
  };
  const Json from_file = run("file", "");
  CHECK(from_file.at("non_default") == Json{"settle", "settle_max_turn_deg"});
  CHECK(from_file.at("options").at("settle") == false);
  const Json flag_wins = run("flag", "--settle-turn 7");
  CHECK(flag_wins.at("options").at("settle_max_turn_deg") == 7);
  CHECK(flag_wins.at("options").at("settle") == false);
  // A bad section is refused in every command, before any work.
  writeJsonFileAtomic(tmp.path / "bad.json", Json{{"placement", {{"setle", false}}}});
  const CliResult bad = runVoxscene("--config " + (tmp.path / "bad.json").string() + " doctor");
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("bad.json: placement") && Catch::Contains("'setle'"));
}
