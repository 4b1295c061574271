// Bounded readers: what a crafted or careless input can make a reader spend is bounded by
// a named limit (--max-memory-gb, --max-input-mb, --max-objects) or refused by name, fast;
// and the smaller cases of bad input (names, seeds, indexes, distances) refused where they
// are read, not after the work.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <fstream>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "test_zip.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/pickle.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/io/upstream_anchors.h"
#include "voxscene/util/limits.h"
#include "voxscene/voxel/vdb_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const std::string kSource = VOXSCENE_SOURCE_DIR;

double secondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A LayoutGPT file of one scene whose prompt is `prompt`.
fs::path layoutGptFile(const fs::path& dir, const std::string& prompt) {
  const Json scene = {{"query_id", 7},
                      {"prompt", prompt},
                      {"object_list", Json::array({Json::array({"nightstand", Json{{"length", 40}, {"width", 40}, {"height", 50},
                                                                               {"left", 10}, {"top", 10}, {"depth", 0},
                                                                               {"orientation", 0}}})})}};
  const fs::path p = dir / "layoutgpt.json";
  writeJsonFileAtomic(p, Json::array({scene}));
  return p;
}

// The limits a test changes, put back at the end of its scope.
struct LimitsScope {
  ResourceLimits saved = resourceLimits();
  ~LimitsScope() { resourceLimits() = saved; }
};

fs::path nativeAnchors(const fs::path& dir, const std::function<void(Json&)>& edit) {
  Json a = readJsonFile(kSource + "/data/examples/bedroom.json");
  edit(a);
  const fs::path p = dir / "anchors.json";
  writeJsonFileAtomic(p, a);
  return p;
}

}  // namespace

TEST_CASE("LayoutGPT prompt: long numbers and long runs are refused by name, fast", "[bounded]") {
  ScratchDir tmp("bounded_prompt");
  UpstreamOptions opt;
  opt.px_per_metre = 100.f;
  const std::string head = "Condition:\nRoom Type: bedroom\nRoom Size: max length ";
  CHECK(readUpstreamAnchors(layoutGptFile(tmp.path, head + "270px, max width 252px\n"), AnchorFormat::kLayoutGpt, opt)
            .front()
            .floor.size() == 4);
  CHECK(readUpstreamAnchors(layoutGptFile(tmp.path, "Room Type: bedroom\nRoom Size: max length 3.5 m , max width 4m"),
                            AnchorFormat::kLayoutGpt, {})
            .front()
            .floor.size() == 4);
  // 400 digits: std::stod threw out_of_range ("internal error") before.
  CHECK_THROWS_WITH(
      readUpstreamAnchors(layoutGptFile(tmp.path, head + std::string(400, '9') + "px, max width 252px"),
                          AnchorFormat::kLayoutGpt, opt),
      Catch::Contains("max length") && Catch::Contains("400 characters"));
  // 50 000 characters of digits or spaces: the regular expression's recursion overflowed
  // the stack before. Digits are refused; spaces are spaces.
  const fs::path digits = layoutGptFile(tmp.path, head + std::string(50000, '1') + "px, max width 252px");
  CHECK_THROWS_WITH(readUpstreamAnchors(digits, AnchorFormat::kLayoutGpt, opt), Catch::Contains("50000 characters"));
  const fs::path spaces = layoutGptFile(tmp.path, head + std::string(50000, ' ') + "200px, max width 252px");
  const double s = secondsOf([&] { CHECK(readUpstreamAnchors(spaces, AnchorFormat::kLayoutGpt, opt).size() == 1); });
  CHECK(s < 5);
  CHECK_THROWS_WITH(readUpstreamAnchors(layoutGptFile(tmp.path, head + "270px, max width 252m"),
                                        AnchorFormat::kLayoutGpt, opt),
                    Catch::Contains("Room Size"));
}

TEST_CASE("VDB reader: a truncated or crafted file is refused from its header, with a short message", "[bounded]") {
  ScratchDir tmp("bounded_vdb");
  InstanceGrid grid(Lattice{0.1f, glm::vec3(0.f)}, glm::ivec3(0), glm::ivec3(20, 10, 20));
  grid.class_names = {"bed"};
  for (int x = 2; x < 15; ++x)
    for (int z = 3; z < 11; ++z) grid.set({x, 1, z}, 1, 0);
  const fs::path whole = tmp.path / "layout.vdb";
  writeInstanceGridVdb(whole, grid);
  CHECK(readInstanceGridVdb(whole).count(1) == grid.count(1));
  // The same grids give the same bytes (the header's UUID is made from the content).
  writeInstanceGridVdb(tmp.path / "again.vdb", grid);
  CHECK(readFileBytes(tmp.path / "again.vdb") == readFileBytes(whole));
  const std::string bytes = readFileBytes(whole);
  for (const std::size_t keep : {bytes.size() - 1, bytes.size() / 2, std::size_t(100), std::size_t(30), std::size_t(5)}) {
    INFO("cut to " << keep << " of " << bytes.size() << " bytes");
    const fs::path cut = tmp.path / "cut.vdb";
    writeFileAtomic(cut, bytes.substr(0, keep));
    std::string message;
    const double s = secondsOf([&] {
      try {
        readInstanceGridVdb(cut);
      } catch (const FormatError& e) {
        message = e.what();
      }
    });
    CHECK_THAT(message, Catch::Contains("cut.vdb") && (Catch::Contains("truncated") || Catch::Contains("OpenVDB")));
    CHECK(message.size() < 300);
    CHECK(s < 5);  // microseconds; before, a cut file took 50 s and 8.7 GB
  }
  // A grid whose dense box claims more than the budget: refused before any voxel is read.
  LimitsScope limits;
  resourceLimits().max_memory_gb = 1e-6;
  CHECK_THROWS_WITH(readInstanceGridVdb(whole), Catch::Contains("--max-memory-gb"));
}

TEST_CASE("npz and pickle: what they inflate to counts against --max-memory-gb", "[bounded]") {
  ScratchDir tmp("bounded_npz");
  LimitsScope limits;
  // A deflated member of 8 MB of zeros (a few KB on disk).
  const std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (2000000,), }";
  std::string npy = std::string("\x93NUMPY\x01\x00", 8);
  const std::string padded = header + std::string(118 - header.size() - 1, ' ') + "\n";
  npy += static_cast<char>(padded.size() & 0xff);
  npy += static_cast<char>(padded.size() >> 8);
  npy += padded + std::string(8'000'000, '\0');
  const fs::path npz = tmp.path / "boxes.npz";
  testzip::writeZip(npz, {{"translations.npy", npy}});
  REQUIRE(fs::file_size(npz) < 100'000);
  resourceLimits().max_memory_gb = 0.001;
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  CHECK_THROWS_WITH(readUpstreamAnchors(npz, AnchorFormat::kAtiss, opt),
                    Catch::Contains("translations.npy") && Catch::Contains("--max-memory-gb"));
  // A pickle of a few hundred bytes whose lists share references: 2^30 numbers.
  std::string p = "\x80\x04";
  p += "K\x01";  // the innermost number
  for (int level = 0; level < 30; ++level) p += "\x94(h" + std::string(1, static_cast<char>(level)) + "h" +
                                                std::string(1, static_cast<char>(level)) + "l";
  p += ".";
  const Pickle doc = parsePickle(p, "shared.pkl");
  resourceLimits().max_memory_gb = 1;
  CHECK_THROWS_WITH(numpyArray(*doc.root, "shared.pkl"), Catch::Contains("--max-memory-gb"));
}

TEST_CASE("anchors input: regular files only, under --max-input-mb, scenes under --max-objects", "[bounded]") {
  ScratchDir tmp("bounded_input");
  const std::string gen = " generate --out " + (tmp.path / "out").string() + " --anchors ";
  auto refused = [&](const std::string& args, const std::string& needle) {
    INFO(args);
    const CliResult r = runCommand("timeout 20 " + std::string(VOXSCENE_BINARY) + " " + args);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains(needle));
  };
  refused(gen + "/dev/zero", "not a regular file");
  const fs::path fifo = tmp.path / "anchors.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  refused(gen + fifo.string(), "not a regular file");  // opened, it would block forever
  const fs::path bedroom = kSource + "/data/examples/bedroom.json";
  refused("--max-input-mb 0.001" + gen + bedroom.string(), "--max-input-mb");
  refused("--max-objects 3" + gen + bedroom.string(), "--max-objects");
  CHECK_FALSE(fs::exists(tmp.path / "out"));
}

TEST_CASE("names, seeds, indexes and distances are checked where they are read", "[bounded]") {
  ScratchDir tmp("bounded_small");
  // Scene ids: none can take a temporary's name, none is too long for one.
  CHECK_FALSE(isSafeName(".a.tmp1"));
  CHECK_FALSE(isSafeName(std::string(250, 'a')));
  CHECK(isSafeName(std::string(kMaxSafeNameBytes, 'a')));
  for (const std::string& id : {std::string(".a.tmp1"), std::string(250, 'a')}) {
    const fs::path a = nativeAnchors(tmp.path, [&](Json& j) { j["scenes"][0]["scene_id"] = id; });
    CHECK_THROWS_WITH(readAnchors(a), Catch::Contains("anchors.json") && Catch::Contains("scene_id"));
  }
  // A duplicate scene id names the file.
  const fs::path dup = nativeAnchors(tmp.path, [](Json& j) { j["scenes"].push_back(j["scenes"][0]); });
  CHECK_THROWS_WITH(readAnchors(dup), Catch::Contains("anchors.json") && Catch::Contains("appears twice"));
  // Seeds: -1 and 2^64 were wrapped; 2^64 - 1 is a seed.
  for (const std::string seed : {"-1", "18446744073709551616", "1e3", "0x10"}) {
    const CliResult r = runVoxscene("--seed " + seed + " doctor");
    INFO(seed << ": " << r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains("--seed"));
  }
  CHECK(runVoxscene("--seed 18446744073709551615 doctor").code == 0);
  // The distance from the room's centre is a distance, not three coordinates.
  const Json far_obj = {{"category", "nightstand"}, {"position", {40, 0.3, 40}}, {"size", {0.25, 0.3, 0.2}}, {"angle", 0}};
  const fs::path far = nativeAnchors(tmp.path, [&](Json& j) { j["scenes"][0]["objects"].push_back(far_obj); });
  CHECK_THROWS_WITH(readAnchors(far), Catch::Contains("56.") && Catch::Contains("from the room's centre"));
  // M3DLayout: an index is the prompt's line, 1 and up.
  const Json m3d = readJsonFile(kSource + "/tests/data/upstream/m3dlayout_release_bedrooms_results.json");
  for (const Json& bad : {Json(-5), Json(std::numeric_limits<std::uint64_t>::max()), Json(0)}) {
    Json j = m3d;
    j["results"][0]["index"] = bad;
    const fs::path p = tmp.path / "x_results.json";
    writeJsonFileAtomic(p, j);
    INFO(bad.dump());
    CHECK_THROWS_WITH(readUpstreamAnchors(p, AnchorFormat::kM3dLayout, {}),
                      Catch::Contains("results[0].index") && Catch::Contains(bad.dump()));
  }
}
