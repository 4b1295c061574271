// Nothing faked: a full disk (a file-size limit) is an error naming the file with
// nothing staged left behind, never a result that looks finished; a run killed between
// any two stages resumes to outputs byte-identical to an uninterrupted run's.
#include <catch2/catch.hpp>

#include <map>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/util/checksum.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const std::string kSource = VOXSCENE_SOURCE_DIR;
const std::string kData = VOXSCENE_TEST_DATA;
const std::string kScene = "synth-bedroom-s1-00741_Bedroom-741";  // data/examples/bedroom.json's one scene

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = sha256File(e.path());
  return files;
}

// Names in `dir` that are temporaries of atomic writes (what a failed run must not leave).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  if (!fs::exists(dir)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (isTemporaryName(e.path().filename().string())) t.push_back(e.path().string());
  return t;
}

struct GenerateRun {
  std::string index;  // asset index of the tiny CAD fixture
  std::string command(const fs::path& out) const {
    return std::string(VOXSCENE_BINARY) + " --quiet --threads 1 generate --anchors " + kSource +
           "/data/examples/bedroom.json --steps 2 --retrieve " + index + " --out " + out.string();
  }
};

GenerateRun prepare(const ScratchDir& tmp) {
  GenerateRun g;
  g.index = (tmp.path / "cad.vsidx").string();
  const CliResult r = runVoxscene("--quiet assets index --future " + kData + "/front_tiny/future --config " + kSource +
                                  "/configs/room_cpu.json --out " + g.index);
  INFO(r.output);
  REQUIRE(r.code == 0);
  return g;
}

}  // namespace

TEST_CASE("a full disk: every failed write exits 1 naming the file, nothing staged is left", "[durable]") {
  ScratchDir tmp("durable_full");
  const GenerateRun g = prepare(tmp);
  const fs::path out = tmp.path / "out";
  // Limits (KB) at which each of the scene's files fails in turn, and one it fits in.
  int failed = 0, fitted = 0;
  for (const int kb : {1, 4, 16, 64, 128, 4096}) {
    fs::remove_all(out);
    const CliResult r = runCommand("bash -c 'ulimit -f " + std::to_string(kb) + "; exec " + g.command(out) + "'");
    INFO("ulimit -f " << kb << ": " << r.output);
    CHECK(temporaries(tmp.path).empty());
    if (r.code == 0) {
      ++fitted;
      CHECK(inspectResultFolder(out / kScene, kScene, {kStageGenerated, kStageRendered, kStageRetrieved}).state ==
            ResultFolderState::kComplete);
    } else {
      ++failed;
      CHECK(r.code == 1);
      CHECK_THAT(r.output, Catch::Contains("File too large") && Catch::Contains(out.string() + "/" + kScene));
      // A scene either failed in its staged folder (not there) or after it (redone on resume).
      CHECK(inspectResultFolder(out / kScene, kScene, {kStageGenerated, kStageRendered, kStageRetrieved}).state !=
            ResultFolderState::kComplete);
    }
  }
  CHECK(failed >= 3);
  CHECK(fitted >= 1);
  // What a failed run left is redone by the next one without a limit.
  const CliResult redo = runCommand(g.command(out));
  INFO(redo.output);
  CHECK(redo.code == 0);
  CHECK(verifyResultManifest(out / kScene).ok);
}

TEST_CASE("a run killed between any two stages resumes to byte-identical results", "[durable]") {
  ScratchDir tmp("durable_kill");
  const GenerateRun g = prepare(tmp);
  const fs::path ref = tmp.path / "uninterrupted";
  REQUIRE(runCommand(g.command(ref)).code == 0);
  const auto expected = snapshot(ref);
  REQUIRE(expected.count(kScene + "/scene.glb"));
  REQUIRE(expected.count(kScene + "/manifest.json"));
  for (const std::string stop : {"generate-before-manifest", "generate-after-scene", "retrieve-after-objects",
                                 "retrieve-before-manifest"}) {
    INFO("killed at " << stop);
    const fs::path out = tmp.path / stop;
    const CliResult killed = runCommand("VOXSCENE_FAILPOINT=" + stop + " " + g.command(out));
    CHECK(killed.code == 128 + 9);  // SIGKILL, as the shell reports it
    const CliResult resumed = runCommand(g.command(out));
    INFO(resumed.output);
    REQUIRE(resumed.code == 0);
    CHECK(lastJsonLine(resumed).at("generated") == 1);
    CHECK(snapshot(out) == expected);
    // Done now: the next run skips it.
    CHECK(lastJsonLine(runCommand(g.command(out))).at("skipped") == 1);
  }
  // A layout.vdb cut short after the run is found by its manifest and redone.
  const fs::path vdb = ref / kScene / "layout.vdb";
  const std::string bytes = readFileBytes(vdb);
  writeFileAtomic(vdb, bytes.substr(0, bytes.size() / 2));
  const CliResult redone = runCommand(g.command(ref));
  INFO(redone.output);
  CHECK(lastJsonLine(redone).at("generated") == 1);
  CHECK(snapshot(ref) == expected);
}
