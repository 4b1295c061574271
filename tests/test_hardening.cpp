// Thirteen cases of bad input, one regression test each: every one is refused
// with exit 1 (or a voxscene::Error) naming the file and field, and nothing outside
// --out is written or lost.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <zip.h>

#include <fstream>

#include "test_cli_run.h"
#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/io/upstream_anchors.h"
#include "voxscene/model/model_package.h"
#include "voxscene/model/vqvae.h"
#include "voxscene/util/checksum.h"
#include "voxscene/util/limits.h"
#include "voxscene/voxel/voxelizer.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const std::string kSource = VOXSCENE_SOURCE_DIR;

// A one-scene native anchors file: a 4 x 4 m bedroom with a nightstand, edited by `edit`.
fs::path anchorsFile(const fs::path& dir, const std::string& name, const std::function<void(Json&)>& edit = {}) {
  Json scene = {{"scene_id", "room-1"},
                {"room_type", "bedroom"},
                {"height", 2.6},
                {"floor", {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}},
                {"objects",
                 {{{"category", "nightstand"}, {"position", {1, 0.3, 1}}, {"size", {0.25, 0.3, 0.2}}, {"angle", 0}}}}};
  if (edit) edit(scene);
  const fs::path p = dir / name;
  writeJsonFileAtomic(p, Json{{"format", "voxscene-anchors"}, {"version", 1}, {"scenes", {scene}}});
  return p;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// One line of stderr that names `needle`, and exit 1.
void checkRefused(const std::string& args, const std::string& needle) {
  INFO(args);
  const CliResult r = runVoxscene(args);
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK(r.output.find(needle) != std::string::npos);
  CHECK(r.output.find("internal error") == std::string::npos);
}

void flipByte(const fs::path& p, std::size_t at) {
  std::string bytes = readFileBytes(p);
  REQUIRE(at < bytes.size());
  bytes[at] = static_cast<char>(bytes[at] ^ 0x5a);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace

TEST_CASE("1. a scene_id that is not one path component is refused, nothing is written outside --out",
          "[hardening]") {
  CHECK(isSafeName("synth-bedroom-s1-00741_Bedroom-741"));
  for (const std::string& bad : std::vector<std::string>{"", ".", "..", "../victim", "/abs/path", "a/b", "a\\b",
                                                       "a\nb", std::string(300, 'x')})
    CHECK_FALSE(isSafeName(bad));
  ScratchDir tmp("hard_paths");
  fs::create_directories(tmp.path / "victim");
  std::ofstream(tmp.path / "victim" / "keep.txt") << "precious";
  for (const std::string& id : std::vector<std::string>{"../victim", (tmp.path / "victim").string()}) {
    const fs::path a = anchorsFile(tmp.path, "a.json", [&](Json& s) { s["scene_id"] = id; });
    CHECK_THROWS_WITH(readAnchors(a), Catch::Contains("scene_id") && Catch::Contains("file name"));
    checkRefused("generate --anchors " + q(a) + " --model " + q(kSource + "/data/models/bedroom") + " --out " +
                     q(tmp.path / "out"),
                 "scene_id");
  }
  CHECK(readFileBytes(tmp.path / "victim" / "keep.txt") == "precious");
  CHECK(fs::directory_iterator(tmp.path / "victim") != fs::directory_iterator());
  // A folder in --out named like a scene but not a result folder is never replaced.
  const fs::path a = anchorsFile(tmp.path, "ok.json");
  fs::create_directories(tmp.path / "out" / "room-1");
  std::ofstream(tmp.path / "out" / "room-1" / "notes.txt") << "mine";
  checkRefused("generate --anchors " + q(a) + " --model " + q(kSource + "/data/models/bedroom") + " --out " +
                   q(tmp.path / "out") + " --overwrite",
               "not result folders (objects.json, layout.vdb) (e.g. 'room-1')");
  CHECK(readFileBytes(tmp.path / "out" / "room-1" / "notes.txt") == "mine");
}

TEST_CASE("2. evaluate exits non-zero when nothing was scored, lists the failures, prints no number",
          "[hardening]") {
  ScratchDir tmp("hard_eval");
  ResultScene s;
  s.scene_id = "room-1";
  s.room_type = "bedroom";
  s.floor = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
  ResultObject o;
  o.category = "nightstand";
  o.anchor = Box{{1, 0.3f, 1}, {0.25f, 0.3f, 0.2f}, 0.f, ""};
  s.objects.push_back(o);  // placed, never retrieved
  fs::create_directories(tmp.path / "res" / "room-1");
  writeResultObjects(tmp.path / "res" / "room-1" / "objects.json", s);
  const fs::path metrics = tmp.path / "metrics.json";
  checkRefused("evaluate --results " + q(tmp.path / "res") + " --out " + q(metrics), "no scene");
  const Json m = readJsonFile(metrics);
  CHECK(m["summary"]["scenes"] == 0);
  CHECK(m["summary"]["I_p"].is_null());
  CHECK(m["summary"]["R_o"].is_null());
  REQUIRE(m["failures"].size() == 1);
  CHECK(m["failures"][0]["error"].get<std::string>().find("retrieved model") != std::string::npos);
}

TEST_CASE("3. corrupt or edited weights, model.json and config.json are refused", "[hardening]") {
  ScratchDir tmp("hard_weights");
  // A package: a flipped byte fails its SHA-256; an unknown key or an edited config fails too.
  const fs::path pkg = tmp.path / "bedroom";
  fs::copy(kSource + "/data/models/bedroom", pkg, fs::copy_options::recursive);
  CHECK_NOTHROW(verifyModelPackage(pkg));
  const fs::path ldm = pkg / "ldm.pt";
  flipByte(ldm, fs::file_size(ldm) / 2);
  CHECK_THROWS_WITH(resolveModelFiles(pkg), Catch::Contains("ldm.pt") && Catch::Contains("SHA-256"));
  fs::copy_file(kSource + "/data/models/bedroom/ldm.pt", ldm, fs::copy_options::overwrite_existing);
  Json info = readJsonFile(pkg / "model.json");
  info["surprise"] = 1;
  writeJsonFileAtomic(pkg / "model.json", info);
  CHECK_THROWS_WITH(verifyModelPackage(pkg), Catch::Contains("model.json") && Catch::Contains("surprise"));
  info.erase("surprise");
  info.erase("sha256");  // an old package: no digests, so the config check must catch the edit
  writeJsonFileAtomic(pkg / "model.json", info);
  Json cfg = readJsonFile(pkg / "config.json");
  cfg["voxel"]["voxel_size"] = 0.05;
  writeJsonFileAtomic(pkg / "config.json", cfg);
  CHECK_THROWS_WITH(verifyModelPackage(pkg), Catch::Contains("config.json") && Catch::Contains("differs"));

  // A checkpoint carries the digest of its weights: a flipped byte in them is caught at load.
  VqvaeConfig vc;
  vc.base_channels = 8;
  vc.codebook_size = 16;
  vc.code_dim = 4;
  const VqvaeModel model(vc, 8, 4, Device::kCpu, 7);
  for (const bool weights_only : {true, false}) {
    const fs::path file = tmp.path / (weights_only ? "weights.pt" : "full.pt");
    weights_only ? model.saveWeights(file, "{}") : model.save(file, "{}");
    VqvaeModel fresh(vc, 8, 4, Device::kCpu, 1);
    CHECK_NOTHROW(fresh.load(file));
    const std::string good = readFileBytes(file);
    int digest_caught = 0;
    for (double at : {0.35, 0.5, 0.65, 0.8}) {
      std::ofstream(file, std::ios::binary | std::ios::trunc) << good;
      flipByte(file, static_cast<std::size_t>(at * static_cast<double>(good.size())));
      try {
        fresh.load(file);
        FAIL("a checkpoint with a flipped byte at " << at << " loaded");
      } catch (const FormatError& e) {
        digest_caught += std::string(e.what()).find("SHA-256") != std::string::npos;
      }
    }
    CHECK(digest_caught >= 1);
  }
}

TEST_CASE("4. sizes that would need absurd memory are refused before allocating", "[hardening]") {
  ScratchDir tmp("hard_limits");
  for (const double half : {1e6, 100.0}) {
    const fs::path a = anchorsFile(tmp.path, "big.json", [&](Json& s) {
      s["floor"] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    });
    CHECK_THROWS_AS(readAnchors(a), LimitError);
    CHECK_THROWS_WITH(readAnchors(a), Catch::Contains("big.json") && Catch::Contains("floor"));
  }
  const fs::path tall = anchorsFile(tmp.path, "tall.json", [](Json& s) { s["height"] = 1e6; });
  CHECK_THROWS_WITH(readAnchors(tall), Catch::Contains("height"));
  // A 1e6 m mesh at 1 cm: refused by the memory budget, naming the limit that raises it.
  Lattice lat;
  lat.voxel_size = 0.01f;
  CHECK_THROWS_WITH(voxelizeMesh(testmesh::box({0, 0, 0}, {1e6f, 1, 1}), lat, VoxelizeOptions{}),
                    Catch::Contains("--max-memory-gb"));
  const fs::path mesh = tmp.path / "cube.obj";
  writeObj(mesh, testmesh::box({0, 0, 0}, {1, 1, 1}));
  checkRefused("voxelize-mesh " + q(mesh) + " --voxel-size 1e-5 --out " + q(tmp.path / "c.vdb"), "cube.obj");
  checkRefused("voxelize-mesh " + q(mesh) + " --resolution 1500 --out " + q(tmp.path / "c.vdb"), "--max-memory-gb");
  CHECK_FALSE(fs::exists(tmp.path / "c.vdb"));
}

TEST_CASE("5. absurd sizes and LayoutGPT values are refused, naming the field", "[hardening]") {
  ScratchDir tmp("hard_values");
  const fs::path huge = anchorsFile(tmp.path, "huge.json", [](Json& s) { s["objects"][0]["size"] = {1e30, 1, 1}; });
  CHECK_THROWS_WITH(readAnchors(huge), Catch::Contains("objects[0]") && Catch::Contains("size[0]"));
  const fs::path tiny = anchorsFile(tmp.path, "tiny.json", [](Json& s) { s["objects"][0]["size"] = {1e-30, 1, 1}; });
  CHECK_THROWS_WITH(readAnchors(tiny), Catch::Contains("size[0]"));
  auto layoutgpt = [&](const std::string& value, const Json& extra) {
    Json s = {{"scene_id", "lg"}, {"room_type", "bedroom"}, {"px_per_metre", 40}, {"floor", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}},
              {"object_list",
               Json::array({Json::array(
                   {"nightstand", Json{{"length", value}, {"width", "16px"}, {"height", "20px"}, {"left", "20px"},
                                       {"top", "20px"}, {"depth", "9px"}, {"orientation", "0 degrees"}}})})}};
    s.update(extra);
    const fs::path p = tmp.path / "lg.json";
    writeJsonFileAtomic(p, s);
    return p;
  };
  CHECK_NOTHROW(readUpstreamAnchors(layoutgpt("21px", Json::object()), AnchorFormat::kLayoutGpt, {}));
  for (const std::string bad : {"1e30px", "12px;", "12 px px"})
    CHECK_THROWS_WITH(readUpstreamAnchors(layoutgpt(bad, Json::object()), AnchorFormat::kLayoutGpt, {}),
                      Catch::Contains("length"));
  // 13. A negative scale in the file is named as such (it used to say "need a scale").
  CHECK_THROWS_WITH(readUpstreamAnchors(layoutgpt("21px", {{"px_per_metre", -40}}), AnchorFormat::kLayoutGpt, {}),
                    Catch::Contains("px_per_metre: must be a positive"));
  const fs::path lg = layoutgpt("21px", Json::object());
  for (const std::string v : {"-40", "nan", "0"})
    checkRefused("generate --anchor-format layoutgpt --px-per-metre " + v + " --anchors " + q(lg) + " --out " +
                     q(tmp.path / "out"),
                 "--px-per-metre");
}

TEST_CASE("6. numeric flags out of range and a bad --config are refused (voxelize-mesh, generate, shared flags)",
          "[hardening]") {
  ScratchDir tmp("hard_flags");
  const fs::path mesh = tmp.path / "cube.obj";
  writeObj(mesh, testmesh::box({0, 0, 0}, {1, 1, 1}));
  const std::string vm = "voxelize-mesh " + q(mesh) + " --out " + q(tmp.path / "c.vdb") + " ";
  for (const std::string flags : {"--voxel-size -1", "--voxel-size 0", "--voxel-size nan", "--resolution 0"})
    checkRefused(vm + flags, flags.substr(0, flags.find(' ')));
  const fs::path a = anchorsFile(tmp.path, "a.json");
  const std::string gen = "generate --anchors " + q(a) + " --out " + q(tmp.path / "out") + " ";
  for (const std::string flags : {"--steps 0", "--attempts 0", "--jobs -3", "--min-inside nan", "--threads -1",
                                   "--max-extent nan", "--max-memory-gb 0"})
    checkRefused(gen + flags, flags.substr(0, flags.find(' ')));
  std::ofstream(tmp.path / "random.json") << "\x01\x02 not json";
  writeJsonFileAtomic(tmp.path / "unknown.json", Json{{"voxel", {{"voxel_sise", 0.05}}}});
  for (const std::string cfg : {"missing.json", "random.json", "unknown.json"})
    checkRefused("--config " + q(tmp.path / cfg) + " " + gen, cfg);
  CHECK_FALSE(fs::exists(tmp.path / "out" / "room-1"));
}

TEST_CASE("7. environment errors are user errors naming the path, found before the work", "[hardening]") {
  ScratchDir tmp("hard_env");
  const fs::path a = anchorsFile(tmp.path, "a.json");
  std::ofstream(tmp.path / "file") << "x";
  const std::string gen = "generate --anchors " + q(a) + " --model " + q(kSource + "/data/models/bedroom") + " --out ";
  checkRefused(gen + q(tmp.path / "file"), "is a file");
  checkRefused(gen + q(tmp.path / "file" / "below"), "is a file");
  checkRefused(gen + "/proc/voxscene-cannot-write-here", "/proc/voxscene-cannot-write-here");
  checkRefused("evaluate --results " + q(tmp.path) + " --out " + q(tmp.path), "is the input");
  fs::create_directories(tmp.path / "a-folder");
  checkRefused("evaluate --results " + q(tmp.path / "file") + " --out " + q(tmp.path / "a-folder"), "is a folder");
  // A failed rename names the reason, not "Success".
  fs::create_directories(tmp.path / "dir" / "inside");
  try {
    writeFileAtomic(tmp.path / "dir", "bytes");
    FAIL("wrote over a folder");
  } catch (const IoError& e) {
    CHECK(std::string(e.what()).find("Success") == std::string::npos);
    CHECK(std::string(e.what()).find((tmp.path / "dir").string()) != std::string::npos);
  }
}

TEST_CASE("8. resume redoes broken result folders, keeps complete ones, cleans stale temporaries", "[hardening]") {
  ScratchDir tmp("hard_resume");
  const fs::path dir = tmp.path / "room-1";
  const std::vector<std::string> generated = {kStageGenerated};
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kAbsent);
  fs::create_directories(dir);
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kForeign);
  ResultScene s;
  s.scene_id = "room-1";
  s.room_type = "bedroom";
  s.floor = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
  writeResultObjects(dir / "objects.json", s);
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kBroken);  // no manifest
  std::ofstream(dir / "layout.vdb") << "vdb";
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kBroken);  // still none
  writeResultManifest(dir, generated);
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kComplete);
  CHECK(inspectResultFolder(dir, "room-2", generated).state == ResultFolderState::kBroken);  // another scene's
  // A stage the manifest does not list (killed before retrieval) is not done.
  const ResultFolderCheck not_retrieved = inspectResultFolder(dir, "room-1", {kStageGenerated, kStageRetrieved});
  CHECK(not_retrieved.state == ResultFolderState::kBroken);
  CHECK_THAT(not_retrieved.detail, Catch::Contains("retrieved"));
  // A truncated file, same name, other size: broken, naming it.
  std::ofstream(dir / "layout.vdb", std::ios::trunc) << "v";
  const ResultFolderCheck truncated = inspectResultFolder(dir, "room-1", generated);
  CHECK(truncated.state == ResultFolderState::kBroken);
  CHECK_THAT(truncated.detail, Catch::Contains("layout.vdb"));
  // Same size, other bytes: the digest tells.
  writeResultManifest(dir, generated);
  std::ofstream(dir / "layout.vdb", std::ios::trunc) << "w";
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kBroken);
  writeResultManifest(dir, generated);
  const std::string json = readFileBytes(dir / "objects.json");
  std::ofstream(dir / "objects.json", std::ios::trunc) << json.substr(0, json.size() / 2);
  CHECK(inspectResultFolder(dir, "room-1", generated).state == ResultFolderState::kBroken);

  fs::create_directories(tmp.path / ".room-1.tmp1a2b3c");
  fs::create_directories(tmp.path / ".room-9.tmp1a2b3c");
  std::ofstream(tmp.path / ".room-1.tmpnothex") << "x";
  CHECK(removeStaleTemporaries(tmp.path, {"room-1"}) == 1);
  CHECK_FALSE(fs::exists(tmp.path / ".room-1.tmp1a2b3c"));
  CHECK(fs::exists(tmp.path / ".room-9.tmp1a2b3c"));
  CHECK(fs::exists(tmp.path / ".room-1.tmpnothex"));
  CHECK(fs::exists(dir));
}

TEST_CASE("9. integrity: a zip entry with a bad CRC, an OBJ vertex that is no number", "[hardening]") {
  ScratchDir tmp("hard_integrity");
  // An .npz whose data bytes changed after the CRC was written (entries are stored).
  const std::string npy = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                          "{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }" + std::string(61, ' ') + "\n" +
                          std::string("\x00\x00\x80\x3f", 4);
  const fs::path npz = tmp.path / "boxes.npz";
  {
    int err = 0;
    zip_t* z = zip_open(npz.string().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    REQUIRE(z != nullptr);
    zip_source_t* src = zip_source_buffer(z, npy.data(), npy.size(), 0);
    const zip_int64_t entry = zip_file_add(z, "room_type.npy", src, ZIP_FL_OVERWRITE);
    REQUIRE(entry >= 0);
    REQUIRE(zip_set_file_compression(z, static_cast<zip_uint64_t>(entry), ZIP_CM_STORE, 0) == 0);
    REQUIRE(zip_close(z) == 0);
  }
  std::string bytes = readFileBytes(npz);
  const std::size_t at = bytes.find(std::string("\x00\x00\x80\x3f", 4));
  REQUIRE(at != std::string::npos);
  bytes[at + 2] = '\x81';
  std::ofstream(npz, std::ios::binary | std::ios::trunc) << bytes;
  UpstreamOptions opt;
  opt.room_type = "bedroom";
  CHECK_THROWS_WITH(readUpstreamAnchors(npz, AnchorFormat::kAtiss, opt), Catch::Contains("CRC"));

  for (const std::string line : {"v a b c", "v 1 2", "v 1 nan 2", "v 1 2 1e999"}) {
    std::ofstream(tmp.path / "m.obj", std::ios::trunc) << "v 0 0 0\nv 1 0 0\n" << line << "\nf 1 2 3\n";
    CHECK_THROWS_WITH(readObj(tmp.path / "m.obj"), Catch::Contains("m.obj") && Catch::Contains("line 3"));
  }
  CHECK(sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_CASE("10. degenerate floors are refused when the anchors are read", "[hardening]") {
  ScratchDir tmp("hard_floor");
  const fs::path line = anchorsFile(tmp.path, "line.json", [](Json& s) { s["floor"] = {{0, 0}, {1, 0}, {2, 0}}; });
  CHECK_THROWS_WITH(readAnchors(line), Catch::Contains("line.json") && Catch::Contains("floor has no area"));
  const fs::path none = anchorsFile(tmp.path, "none.json", [](Json& s) { s["floor"] = Json::array(); });
  CHECK_THROWS_WITH(readAnchors(none), Catch::Contains("none.json") && Catch::Contains("floor is empty"));
  checkRefused("generate --anchors " + q(none) + " --model " + q(kSource + "/data/models/bedroom") + " --out " +
                   q(tmp.path / "out"),
               "none.json");
  CHECK_FALSE(fs::exists(tmp.path / "out"));  // a refused run leaves nothing behind
}

TEST_CASE("13. a folder where a file is expected says so", "[hardening]") {
  ScratchDir tmp("hard_messages");
  checkRefused("generate --anchors " + q(tmp.path) + " --out " + q(tmp.path / "out"), "is a folder");
  fs::create_directories(tmp.path / "res" / "r");
  checkRefused("retrieve --result " + q(tmp.path / "res") + " --index " + q(tmp.path), "is a folder");
}
