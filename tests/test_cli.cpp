// Smoke tests of the real binary on the tiny fixtures: exit codes, outputs, messages.
#include <catch2/catch.hpp>

#include <cstdio>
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

TEST_CASE("--device and --sampler take their enums' names only", "[cli]") {
  const CliResult bad_device = runVoxscene("--device tpu doctor");
  CHECK(bad_device.code == 1);
  CHECK_THAT(bad_device.output, Catch::Contains("--device: 'tpu' is neither cpu nor cuda"));
  CHECK(runVoxscene("--device cpu doctor").code == 0);
  const CliResult bad_sampler = runVoxscene("generate --anchors nowhere.json --out nowhere --sampler ddpx");
  CHECK(bad_sampler.code == 1);
  CHECK_THAT(bad_sampler.output, Catch::Contains("--sampler: 'ddpx' is neither ddim nor ddpm"));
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

  r = runVoxscene(args);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("1 already there"));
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
