// Writes the seeds that the repository has no fixture file for (scripts/fuzz.sh runs it
// into build-fuzz/seeds/): .npz scenes, single .npy members for fuzz_npy, an
// objects.json, and an asset index valid against asset_index_fixture.h. Made from
// the writers of the code under test, so the seeds follow the formats as they change.
//   make_seeds OUT_DIR  ->  OUT_DIR/{npz,npy,result,asset_index}/...
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "asset_index_fixture.h"
#include "npz_scene.h"
#include "result_scene_sample.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/retrieve/asset_index.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

void writeBytes(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

void npzSeeds(const fs::path& out) {
  const fuzz::NpzMembers all = fuzz::validBedroomMembers();
  fs::create_directories(out / "npz");
  fuzz::writeNpz(out / "npz" / "bedroom.npz", all);
  // The ATISS subset alone (no objectness, no class_names, floor as an ordered polygon).
  fuzz::NpzMembers atiss;
  for (const auto& m : all)
    if (m.first != "objectness" && m.first != "class_names" && m.first != "floor_plan_faces") atiss.push_back(m);
  fuzz::writeNpz(out / "npz" / "atiss_polygon.npz", atiss);
  // fuzz_npy: selector byte (member + M * format) then the member's bytes.
  for (std::size_t f = 0; f < 3; ++f)
    for (std::size_t m = 0; m < all.size(); ++m)
      writeBytes(out / "npy" / (all[m].first + "_" + std::to_string(f) + ".bin"),
                 std::string(1, static_cast<char>(m + all.size() * f)) + all[m].second);
}

void resultSeed(const fs::path& out) {
  ResultScene s = testing::sampleResultScene();
  s.scene_id = "scene-0";  // fuzz_result's folder name
  s.structure.push_back({Box{{1.f, 1.f, 1.f}, {0.5f, 1.f, 0.2f}, 0.f, "largeshelf"}, "shelf_body.obj"});
  fs::create_directories(out / "result");
  writeResultObjects(out / "result" / "objects.json", s);
}

// The index as `save` writes it, its header then pointed at the fixture's CAD folder
// (save writes the future_root and model_info hash of a built index; fromAssets has none).
void indexSeed(const fs::path& out) {
  const ProjectConfig cfg = fuzz::indexConfig();
  const int k = cfg.retrieve.asset_resolution;
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(k) * k * k, 0);
  occ[0] = occ[5] = occ[21] = 1;
  IndexedAsset a;
  a.model_id = "bed-1";
  a.category = "double bed";
  a.classes = {{"bedroom", "double_bed"}};
  a.centre = {0.f, 0.4f, 0.f};
  a.half_size = {1.f, 0.4f, 1.1f};
  a.shape = UnitShape::fromOccupancy(occ, k);
  const fs::path tmp = out / "asset_index" / "from_save.tmp";
  fs::create_directories(tmp.parent_path());
  AssetIndex::fromAssets({a}, k, assetIndexKey(cfg)).save(tmp);
  const std::string bytes = readFileBytes(tmp);
  fs::remove(tmp);

  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data() + 8, 8);
  Json header = parseJson(bytes.substr(16, n), tmp.string());
  header["future_root"] = fuzz::kCadFolder;
  const fs::path cad = out / "asset_index" / "cad-scratch";
  fuzz::writeCadFolder(cad);
  header["model_info_hash"] = fileHash(cad / fuzz::kCadFolder / "model_info.json");
  fs::remove_all(cad);
  const std::string h = header.dump();
  const std::uint64_t len = h.size();
  std::string patched = bytes.substr(0, 8);
  patched.append(reinterpret_cast<const char*>(&len), 8);
  patched += h;
  patched += bytes.substr(16 + n);
  writeBytes(out / "asset_index" / "one_model.vsidx", patched);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds OUT_DIR\n");
    return 2;
  }
  try {
    const fs::path out = argv[1];
    npzSeeds(out);
    resultSeed(out);
    indexSeed(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
