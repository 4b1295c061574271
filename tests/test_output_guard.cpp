// The output guard (io/output_guard.h) on every subcommand: run against an unrelated
// folder that holds a user's file, and against its own input, each command exits 1 and
// every file there is as it was, nothing added. A subcommand `voxscene --help` lists
// without a row here fails the test, so a command added later cannot skip the guard.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/util/checksum.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const std::string kSource = VOXSCENE_SOURCE_DIR;

// Every file under `dir` with its digest: what must not change.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? sha256File(e.path()) : "<dir>";
  return files;
}

// The subcommands `voxscene --help` lists.
std::set<std::string> helpSubcommands() {
  const CliResult r = runVoxscene("--help");
  REQUIRE(r.code == 0);
  std::set<std::string> names;
  // The subcommands follow the options, under headings "1. Data: ...", "2. Training", ...
  const std::size_t first_group = r.output.find("\n1. ");
  REQUIRE(first_group != std::string::npos);
  std::istringstream in(r.output.substr(first_group + 1));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string name;
    if (line.rfind("  ", 0) == 0 && words >> name) names.insert(name);
  }
  return names;
}

struct GuardRow {
  std::string command;  // as --help lists it
  std::string args;     // {IN}: the input folder; {OUT}: the output under test
  // "": the output is a folder ({OUT} = the unrelated folder, then {IN});
  // a name: the output is a file ({OUT} = the unrelated folder's file, then {IN}/name);
  // "-": the command writes no output (it prints its result).
  std::string file;
};

std::string fill(std::string s, const std::string& key, const std::string& value) {
  for (std::size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

}  // namespace

TEST_CASE("output guard: every subcommand refuses an unrelated folder and its own input, changing nothing",
          "[guard]") {
  ScratchDir tmp("guard_table");
  const fs::path in = tmp.path / "input", user = tmp.path / "user";
  fs::create_directories(in);
  fs::create_directories(user);
  std::ofstream(user / "notes.txt") << "a user's file\n";
  std::ofstream(in / "keep.txt") << "the input's own file\n";
  fs::copy_file(kSource + "/data/examples/bedroom.json", in / "a.json");
  fs::copy_file(kSource + "/data/examples/shelf_body.obj", in / "mesh.obj");
  std::ofstream(in / "catalog.sh3f") << "not read: the guard comes first";

  const std::vector<GuardRow> rows = {
      {"doctor", "doctor", "-"},
      {"assets", "assets import-sh3d {IN}/catalog.sh3f --out {OUT}", ""},
      {"assets", "assets index --future {IN} --out {OUT}", "cad.vsidx"},
      {"voxelize", "voxelize --front {IN}/a.json --future {IN} --out {OUT}", ""},
      {"synth", "synth --room-type bedroom --count 1 --future {IN} --out {OUT}", ""},
      {"voxelize-mesh", "voxelize-mesh {IN}/mesh.obj --resolution 8 --out {OUT}", "mesh.obj"},
      {"evaluate", "evaluate --results {IN} --out {OUT}", "keep.txt"},
      {"render", "render {IN}/a.json --out {OUT}", "a.json"},
      {"retrieve", "retrieve --result {OUT} --index {IN}/cad.vsidx", ""},
      {"gt-result", "gt-result --grid {IN} --out {OUT}", ""},
      {"blocks", "blocks --rooms {IN} --out {OUT}", ""},
      {"train-vqvae", "train-vqvae --data {IN} --out {OUT} --steps 1", ""},
      {"eval-vqvae", "eval-vqvae --model {IN} --data {IN}", "-"},
      {"train-ldm", "train-ldm --data {IN} --vqvae {IN} --out {OUT} --steps 1", ""},
      {"generate", "generate --anchors {IN}/a.json --out {OUT} --steps 2", ""},
      {"solve-boxes", "solve-boxes --anchors {IN}/a.json --out {OUT}", "a.json"},
      {"export-model", "export-model --ldm {IN} --out {OUT} --room-type bedroom", ""},
      {"demo", "demo --examples {IN} --out {OUT}", ""},
      {"report", "report {IN} --out {OUT}", ""},
      {"eval-ldm", "eval-ldm --model {IN} --data {IN}", "-"},
      {"simulate", "simulate {IN} --write-settled {OUT}", ""},
      {"simulate", "simulate {IN} --out {OUT}", "keep.txt"},
  };
  std::set<std::string> covered;
  for (const auto& r : rows) covered.insert(r.command);
  for (const auto& name : helpSubcommands()) {
    INFO("subcommand without a row in the output guard table: " << name);
    CHECK(covered.count(name));
  }

  const auto user_before = snapshot(user), in_before = snapshot(in);
  for (const auto& row : rows) {
    if (row.file == "-") continue;
    const std::string unrelated = row.file.empty() ? user.string() : (user / "notes.txt").string();
    const std::string own = row.file.empty() ? in.string() : (in / row.file).string();
    for (const std::string& out : {unrelated, own}) {
      const std::string args = fill(fill(row.args, "{IN}", in.string()), "{OUT}", out);
      INFO(args);
      const CliResult r = runVoxscene("--quiet " + args);
      INFO(r.output);
      CHECK(r.code == 1);
      CHECK(r.output.find("internal error") == std::string::npos);
      CHECK(snapshot(user) == user_before);
      CHECK(snapshot(in) == in_before);
    }
  }
}

TEST_CASE("output guard: what a command may write over", "[guard]") {
  ScratchDir tmp("guard_unit");
  const fs::path empty = tmp.path / "empty";
  fs::create_directories(empty);
  CHECK_NOTHROW(guardOutput(tmp.path / "absent" / "deeper", OutputKind::kReport, {}));
  CHECK_NOTHROW(guardOutput(empty, OutputKind::kReport, {}));
  // A report replaces a report, not a folder of the user's.
  const fs::path report = tmp.path / "report";
  fs::create_directories(report / "scenes");
  writeFileAtomic(report / "index.html", "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>voxscene report</title>");
  CHECK_NOTHROW(guardOutput(report, OutputKind::kReport, {}));
  std::ofstream(empty / "notes.txt") << "x";
  CHECK_THROWS_WITH(guardOutput(empty, OutputKind::kReport, {}), Catch::Contains("notes.txt"));
  // Only the temporaries an interrupted write left, and the batch scripts' logs: still
  // the command's own.
  const fs::path runs = tmp.path / "results";
  fs::create_directories(runs / ".room-1.tmp1a2b3c");
  std::ofstream(runs / ".shard_0.log") << "log";
  CHECK_NOTHROW(guardOutput(runs, OutputKind::kResults, {}));
  // A hidden file of the user's is a file of the user's.
  std::ofstream(runs / ".profile") << "x";
  CHECK_THROWS_AS(guardOutput(runs, OutputKind::kResults, {}), IoError);
  // An output inside an input is fine (demo's report inside its results); one that is or
  // contains an input is not, whatever the path's spelling.
  const fs::path results = tmp.path / "demo";
  fs::create_directories(results / "bedroom");
  CHECK_NOTHROW(guardOutput(results / "report", OutputKind::kReport, {results}));
  CHECK_THROWS_WITH(guardOutput(results, OutputKind::kReport, {results / "bedroom" / ".." / "bedroom"}),
                    Catch::Contains("contains the input"));
  CHECK_THROWS_WITH(guardOutput(tmp.path / "demo/", OutputKind::kReport, {results}), Catch::Contains("is the input"));
  // Files: an existing file of another kind is not replaced.
  CHECK_THROWS_WITH(guardOutput(empty / "notes.txt", OutputKind::kPng, {}), Catch::Contains("not a PNG"));
  CHECK_THROWS_WITH(guardOutput(empty, OutputKind::kPng, {}), Catch::Contains("is a folder"));
}

// A block cache of real size: its index.json lists thousands of blocks before the
// "format" key (keys sorted), well past the first MB; a rerun of `blocks` (the training
// script's resume) writes into it again.
TEST_CASE("output guard: a large block cache is still the blocks command's own", "[guard]") {
  ScratchDir tmp("guard_large_blocks");
  const fs::path cache = tmp.path / "blocks";
  fs::create_directories(cache);
  Json blocks = Json::array();
  for (int i = 0; i < 20000; ++i) blocks.push_back(Json{{"scene_id", "synth-bedroom-s1-" + std::to_string(i)}, {"object", i}});
  const Json index = {{"blocks", blocks}, {"class_names", Json::array()}, {"format", "voxscene-blocks"}};
  writeJsonFileAtomic(cache / "index.json", index);
  REQUIRE(fs::file_size(cache / "index.json") > (1u << 20));
  std::ofstream(cache / "shard-00000.json") << "{}";
  std::ofstream(cache / "shard-00000.vxb") << "x";
  CHECK_NOTHROW(guardOutput(cache, OutputKind::kBlocks, {}));
  // Without the format key it is not ours.
  writeJsonFileAtomic(cache / "index.json", Json{{"blocks", blocks}});
  CHECK_THROWS_WITH(guardOutput(cache, OutputKind::kBlocks, {}), Catch::Contains("not a block cache"));
}
