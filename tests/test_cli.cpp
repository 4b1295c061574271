// Smoke tests of the real binary on the tiny fixtures: exit codes, outputs, messages.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/config.h"
#include "voxscene/io/json_io.h"
#include "voxscene/voxel/vdb_io.h"

namespace fs = std::filesystem;
using namespace voxscene;

namespace {

const std::string kData = VOXSCENE_TEST_DATA;
const std::string kConfigs = std::string(VOXSCENE_SOURCE_DIR) + "/configs";

}  // namespace

TEST_CASE("doctor prints the runtime settings", "[cli]") {
  const CliResult r = runVoxscene("doctor --threads 2");
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("threads 2"));
  CHECK_THAT(r.output, Catch::Contains("BLAS"));
  CHECK_THAT(r.output, Catch::Contains("M_MMAP_MAX=0"));
}

TEST_CASE("the flags --device and --sampler take their enums' names only", "[cli]") {
  const CliResult bad_device = runVoxscene("--device tpu doctor");
  CHECK(bad_device.code == 1);
  CHECK_THAT(bad_device.output, Catch::Contains("--device: 'tpu' is neither cpu nor cuda"));
  CHECK(runVoxscene("--device cpu doctor").code == 0);
  const CliResult bad_sampler = runVoxscene("generate --anchors nowhere.json --out nowhere --sampler ddpx");
  CHECK(bad_sampler.code == 1);
  CHECK_THAT(bad_sampler.output, Catch::Contains("--sampler: 'ddpx' is neither ddim nor ddpm"));
}

TEST_CASE("the top-level help lists the subcommands in pipeline order, under one heading a stage", "[cli]") {
  const CliResult help = runVoxscene("--help");
  REQUIRE(help.code == 0);
  const std::string& out = help.output;
  std::size_t at = 0;
  // Each heading, then the first and last subcommand of its stage, in this order.
  for (const char* word : {"1. Data", "  assets ", "  blocks ", "2. Training", "  train-vqvae ", "  export-model ",
                           "3. Generation", "  generate ", "  demo ", "4. Evaluation", "  evaluate ", "  report ",
                           "5. Tools", "  doctor "}) {
    CAPTURE(word);
    const std::size_t next = out.find(word, at);
    REQUIRE(next != std::string::npos);
    at = next;
  }
}

TEST_CASE("retrieve and generate --retrieve take the same placement flags", "[cli]") {
  const CliResult retrieve = runVoxscene("retrieve --help");
  const CliResult generate = runVoxscene("generate --help");
  REQUIRE(retrieve.code == 0);
  REQUIRE(generate.code == 0);
  for (const char* flag : {"--no-fit", "--no-anchor-first", "--anchor-starts", "--no-settle", "--settle-move",
                           "--settle-shrink", "--settle-turn", "--settle-contact-ok", "--no-last-resort"}) {
    CAPTURE(flag);
    CHECK_THAT(retrieve.output, Catch::Contains(flag));
    CHECK_THAT(generate.output, Catch::Contains(flag));
  }
  const CliResult bad = runVoxscene("generate --anchors nowhere.json --out nowhere --settle-turn 90");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("--settle-turn"));
}

TEST_CASE("voxelize writes one folder per room and resumes", "[cli]") {
  ScratchDir scratch("cli_voxelize");
  const fs::path& out = scratch.path;
  const std::string args = "voxelize --front " + kData + "/front_tiny/house.json --future " + kData +
                           "/front_tiny/future --room-type bedroom --config " + kConfigs +
                           "/room_cpu.json --out " + out.string();
  CliResult r = runVoxscene(args);
  INFO(r.output);
  REQUIRE(r.code == 0);
  const fs::path room = out / "house-tiny_MasterBedroom-101";
  REQUIRE(fs::exists(room / "objects.json"));
  const Json side = readJsonFile(room / "objects.json");
  CHECK(side["objects"].size() == 2);
  CHECK(side["voxel_size"].get<double>() == Approx(0.075));
  for (const auto& o : side["objects"]) CHECK(o["voxels"].get<int>() > 0);
  CHECK(readJsonFile(room / "config.json")["voxel"]["voxel_size"].get<double>() == Approx(0.075));
  const InstanceGrid g = readInstanceGridVdb(room / "grid.vdb");
  CHECK(g.count(1) == side["objects"][0]["voxels"].get<std::size_t>());
  CHECK(g.count(InstanceGrid::kStructure) == side["structure_voxels"].get<std::size_t>());

  CHECK(lastJsonLine(r).at("rooms") == 1);
  r = runVoxscene(args);
  CHECK(r.code == 0);
  const Json again = lastJsonLine(r);
  CHECK(again.at("rooms") == 0);
  CHECK(again.at("rooms_existing") == 1);
}

TEST_CASE("voxelize reports malformed input by file and line, and writes nothing", "[cli]") {
  ScratchDir scratch("cli_bad");
  const fs::path& out = scratch.path;
  const fs::path house = out / "broken.json";
  std::ofstream(house) << "{\n  \"uid\": \"x\",\n  \"furniture\": [ {\"uid\": 1,, }\n}\n";
  const CliResult r = runVoxscene("voxelize --front " + house.string() + " --future " + kData +
                          "/front_tiny/future --room-type bedroom --out " + (out / "rooms").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("broken.json") && Catch::Contains("line 3"));
  CHECK_FALSE(fs::exists(out / "rooms" / "x_MasterBedroom-101"));
}

TEST_CASE("configs: unknown keys and bad values are rejected with file and key", "[cli]") {
  ScratchDir scratch("cli_cfg");
  const fs::path& dir = scratch.path;
  std::ofstream(dir / "typo.json") << R"({"voxel": {"voxel_sise": 0.05}})";
  CliResult r = runVoxscene("voxelize-mesh " + kData + "/front_tiny/future/bed-0001/raw_model.obj --config " +
                    (dir / "typo.json").string() + " --out " + (dir / "x.vdb").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("typo.json.voxel") && Catch::Contains("unknown key 'voxel_sise'"));
  std::ofstream(dir / "neg.json") << R"({"block": {"size": 30}})";
  r = runVoxscene("doctor --config " + (dir / "neg.json").string());
  CHECK(r.code == 1);  // a given config is checked by every command, also one that does not use it
  CHECK_THAT(r.output, Catch::Contains("block.size"));
  r = runVoxscene("voxelize-mesh " + kData + "/front_tiny/future/bed-0001/raw_model.obj --config " +
          (dir / "neg.json").string() + " --out " + (dir / "x.vdb").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("block.size"));
  CHECK_FALSE(fs::exists(dir / "x.vdb"));
}

TEST_CASE("every shipped config loads", "[cli]") {
  for (const char* name : {"room_cpu", "shelf_cpu", "paper_3dfront", "paper_shelf"}) {
    INFO(name);
    CHECK_NOTHROW(loadConfig(kConfigs + "/" + name + ".json"));
  }
  CHECK(loadConfig(kConfigs + "/paper_3dfront.json").block.size == 64);
  CHECK(loadConfig(kConfigs + "/paper_shelf.json").block.shift_extent == glm::ivec3(6, 6, 6));
  CHECK(loadConfig(kConfigs + "/shelf_cpu.json").voxel.voxel_size == Approx(0.01f));  // the paper's shelf voxel
  CHECK(loadConfig(kConfigs + "/paper_3dfront.json").ldm.learning_rate == Approx(1e-5f));
}

TEST_CASE("voxelize-mesh writes an occupancy VDB and prints its counts", "[cli]") {
  ScratchDir scratch("cli_mesh");
  const fs::path& dir = scratch.path;
  const fs::path vdb = dir / "bed.vdb";
  const CliResult r = runVoxscene("voxelize-mesh " + kData + "/front_tiny/future/bed-0001/raw_model.obj --resolution 32 --out " +
                          vdb.string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  const Json j = parseJson(r.output.substr(r.output.find('{')), "stdout");
  Lattice lat;
  const OccupancyGrid occ = readOccupancyVdb(vdb, &lat);
  std::size_t n = 0;
  for (auto c : occ.data) n += c;
  CHECK(n == j["solid_voxels"].get<std::size_t>());
  CHECK(n > 0);
  const CliResult missing = runVoxscene("voxelize-mesh " + (dir / "nope.obj").string() + " --voxel-size 0.1 --out " +
                                (dir / "n.vdb").string());
  CHECK(missing.code == 1);
  CHECK_THAT(missing.output, Catch::Contains("nope.obj"));
}

// LayoutGPT's released structure through the real binary: nothing but the format.
TEST_CASE("generate reads LayoutGPT's released files as they are", "[cli]") {
  ScratchDir tmp("cli_layoutgpt");
  const std::string up = std::string(VOXSCENE_SOURCE_DIR) + "/tests/data/upstream/";
  const CliResult r = runVoxscene("--threads 1 generate --no-retrieve --anchor-format layoutgpt --steps 4 --anchors " +
                                  up + "layoutgpt_release_bedroom.json --out " + (tmp.path / "bed").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  const Json summary = lastJsonLine(r);
  CHECK(summary.at("generated") == 2);
  CHECK(summary.at("objects") == 7);
  CHECK(summary.at("dropped") == 1);
  const Json objects =
      readJsonFile(tmp.path / "bed" / "00000000-0000-4000-8000-000000000001_Bedroom-1" / "objects.json");
  const Json& lamp = objects.at("objects").back();
  CHECK(lamp.at("category") == "floor_lamp");
  CHECK(lamp.at("status") == "rejected");
  CHECK_THAT(lamp.at("reason").get<std::string>(), Catch::Contains("no bedroom class"));
  // Living rooms are normalised: without a scale, one line saying it is missing.
  const std::string living = up + "layoutgpt_release_livingroom.json";
  const CliResult no_scale = runVoxscene("generate --anchor-format layoutgpt --anchors " + living + " --out " +
                                         (tmp.path / "liv").string());
  CHECK(no_scale.code == 1);
  CHECK_THAT(no_scale.output, Catch::Contains("scale is missing"));
  CHECK(std::count(no_scale.output.begin(), no_scale.output.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(tmp.path / "liv"));
  const CliResult strict = runVoxscene("generate --anchor-format layoutgpt --unknown-category error --anchors " + up +
                                       "layoutgpt_release_bedroom.json --out " + (tmp.path / "strict").string());
  CHECK(strict.code == 1);
  CHECK_THAT(strict.output, Catch::Contains("object_list[2]") && Catch::Contains("floor_lamp"));
}

// M3DLayout's and MiDiffusion's outputs through the real binary (solve-boxes reads them
// as generate does): the one missing piece named in one line, then read.
TEST_CASE("M3DLayout's _results.json and MiDiffusion's results.pkl through the binary", "[cli]") {
  ScratchDir tmp("cli_m3d_midiff");
  const std::string up = std::string(VOXSCENE_SOURCE_DIR) + "/tests/data/upstream/";
  const std::string out = " --out " + (tmp.path / "boxes.json").string();
  const std::string m3d = "solve-boxes --anchor-format m3dlayout --anchors " + up + "m3dlayout_release_bedrooms_results.json";
  const CliResult no_type = runVoxscene(m3d + out);
  CHECK(no_type.code == 1);
  CHECK_THAT(no_type.output, Catch::Contains("names no room type; give it (room_type)"));
  const CliResult m = runVoxscene("--quiet " + m3d + " --room-type bedroom --room-size 3.4 3.2" + out);
  INFO(m.output);
  REQUIRE(m.code == 0);
  const Json boxes = readJsonFile(tmp.path / "boxes.json");
  REQUIRE(boxes.at("scenes").size() == 2);
  CHECK(boxes.at("scenes")[0].at("scene_id") == "bedrooms_0001");
  const std::string pkl = "solve-boxes --anchor-format midiffusion --anchors " + up + "midiffusion_results.pkl";
  const CliResult no_floor = runVoxscene(pkl + out);
  CHECK(no_floor.code == 1);
  CHECK_THAT(no_floor.output, Catch::Contains("holds no floor") && Catch::Contains("dataset_dir"));
  CHECK(std::count(no_floor.output.begin(), no_floor.output.end(), '\n') == 1);
  const CliResult d = runVoxscene("--quiet " + pkl + " --room-size 4 4" + out);
  INFO(d.output);
  REQUIRE(d.code == 0);
  CHECK(readJsonFile(tmp.path / "boxes.json").at("scenes").size() == 3);
}

// `cmake --install` into a temporary prefix: the installed binary finds its configs,
// models and examples under P/share/voxscene, run from another folder, and the demo
// runs there (its CAD imported into the prefix or the user's cache, not the source tree).
TEST_CASE("the installed binary runs the demo from any folder on its own files", "[cli][install]") {
  ScratchDir tmp("cli_install");
  const fs::path prefix = tmp.path / "prefix", work = tmp.path / "work";
  fs::create_directories(work);
  const std::string install = "cmake --install " + std::string(VOXSCENE_BUILD_DIR) + " --prefix " + prefix.string() +
                              " > " + (tmp.path / "install.log").string() + " 2>&1";
  REQUIRE(std::system(install.c_str()) == 0);
  const fs::path share = prefix / "share" / "voxscene";
  CHECK(fs::is_regular_file(share / "configs" / "room_cpu.json"));
  CHECK(fs::is_regular_file(share / "configs" / "upstream" / "layoutgpt.json"));
  CHECK(fs::is_regular_file(share / "data" / "models" / "bedroom" / "ldm.pt"));
  CHECK(fs::is_regular_file(share / "data" / "examples" / "bedroom.json"));
  // Nothing of the environment points back at the source tree; XDG_CACHE_HOME keeps a CAD
  // import out of the user's home.
  const std::string run = "cd " + work.string() +
                          " && env -u VOXSCENE_DATA_DIR -u VOXSCENE_MODELS -u VOXSCENE_CONFIGS -u VOXSCENE_CAD XDG_CACHE_HOME=" +
                          (tmp.path / "cache").string() + " " + (prefix / "bin" / "voxscene").string() + " ";
  // Nothing it loads lives in the build folder (which a user deletes after installing).
  const CliResult libs = runCommand("ldd " + (prefix / "bin" / "voxscene").string());
  CHECK(libs.code == 0);
  CHECK_THAT(libs.output, !Catch::Contains(std::string(VOXSCENE_BUILD_DIR)) && !Catch::Contains("not found"));
  const CliResult doctor = runCommand(run + "doctor");
  INFO(doctor.output);
  REQUIRE(doctor.code == 0);
  CHECK_THAT(doctor.output, Catch::Contains("data: " + share.string()));
  CHECK_THAT(doctor.output, !Catch::Contains(std::string(VOXSCENE_SOURCE_DIR) + "/configs"));
  const CliResult demo = runCommand(run + "--threads 1 demo --only bedroom --out demo");
  INFO(demo.output);
  REQUIRE(demo.code == 0);
  bool glb = false;
  for (const auto& e : fs::recursive_directory_iterator(work / "demo")) glb = glb || e.path().filename() == "scene.glb";
  CHECK(glb);
  CHECK(fs::is_regular_file(work / "demo" / "report" / "index.html"));  // with the installed three.js
  CHECK_THAT(demo.output, !Catch::Contains(std::string(VOXSCENE_SOURCE_DIR) + "/data"));
}

// scripts/slurm/*.sbatch through scripts/run_shards_local.sh (the stand-in without Slurm):
// three scenes over two shards into one folder, then one merged evaluate.
TEST_CASE("the Slurm batch run as local processes: sharded generate and retrieve, one merged evaluate", "[cli]") {
  ScratchDir tmp("cli_shards");
  const std::string src = VOXSCENE_SOURCE_DIR;
  std::ofstream(tmp.path / "anchors.json") << exampleBedroomCopies(3).dump();
  const std::string index = (tmp.path / "cad.vsidx").string();
  REQUIRE(runVoxscene("--quiet assets index --future " + kData + "/front_tiny/future --config " + kConfigs +
                      "/room_cpu.json --out " + index)
              .code == 0);
  const fs::path out = tmp.path / "out";
  const std::string env = "N=2 ANCHORS=" + (tmp.path / "anchors.json").string() + " OUT=" + out.string() +
                          " INDEX=" + index + " GENERATE_FLAGS='--steps 4' VOXSCENE=" + VOXSCENE_BINARY + " ";
  const CliResult r = runCommand(env + "bash " + src + "/scripts/run_shards_local.sh");
  const std::string& output = r.output;
  INFO(output);
  REQUIRE(r.code == 0);
  const Json merged = Json::parse(output.substr(output.rfind("{\"shards\"")));
  CHECK(merged.at("shards") == 2);
  CHECK(merged.at("generate").at("generated") == 3);
  CHECK(merged.at("generate").at("scenes") == 3);  // 2 + 1: the shards split the scenes
  for (int k = 0; k < 3; ++k) CHECK(fs::is_regular_file(out / ("room-" + std::to_string(k)) / "objects.json"));
  const Json metrics = readJsonFile(out / "metrics.json");
  CHECK(metrics.at("summary").at("scenes_found") == 3);
}
