#include "voxscene/retrieve/asset_index.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/future_db.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/util/checksum.h"
#include "voxscene/util/cores.h"
#include "voxscene/util/progress.h"
#include "voxscene/util/random.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[8] = {'V', 'O', 'X', 'S', 'I', 'D', 'X', '1'};
// Version 2 ends with the SHA-256 (64 hex digits) of everything between the 16-byte
// preamble and itself, so a flipped byte in the header or the grids is caught.
constexpr int kIndexVersion = 2;
constexpr std::size_t kDigestChars = 64;

std::string hex(std::uint64_t v) { return fmt::format("{:016x}", v); }

std::vector<ClassTable> allClassTables() {
  std::vector<ClassTable> tables;
  const fs::path dir = configsDir() / "classes";
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) tables.push_back(ClassTable::fromFile(f));
  if (tables.empty()) throw ConfigError("assets index: no class tables in " + dir.string());
  return tables;
}

Json vec3Json(const glm::vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

std::string assetIndexKey(const ProjectConfig& cfg) {
  const VoxelizeOptions o = voxelizeOptions(cfg.voxel);
  const std::string what = fmt::format("asset_resolution={};surface_band={};parity={};hole_fill={}",
                                       cfg.retrieve.asset_resolution, o.surface_band, o.parity, o.hole_fill);
  return hex(fnv1a64(what));
}

std::string fileHash(const fs::path& path) { return hex(fnv1a64(readFileBytes(path))); }

std::string assetClass(const IndexedAsset& a, const std::string& room_type) {
  auto it = a.classes.find(room_type);
  return it == a.classes.end() ? std::string() : it->second;
}

UnitShape voxelizeUnitShape(const Mesh& mesh, int k, const VoxelizeOptions& opt, Aabb* bounds) {
  const Aabb b = mesh.bounds();
  if (bounds) *bounds = b;
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(k) * k * k, 0);
  if (b.empty()) return UnitShape::fromOccupancy(occ, k);
  // Per-axis map of the bounding box onto [0, K]^3 (cell units, lattice of size 1).
  const glm::vec3 ext = glm::max(b.extent(), glm::vec3(1e-3f));
  const glm::vec3 lo = b.centre() - 0.5f * ext;
  Mesh unit = mesh;
  for (auto& v : unit.vertices) v = (v - lo) / ext * static_cast<float>(k);
  Lattice lat;
  lat.voxel_size = 1.f;
  const OccupancyGrid g = voxelizeMesh(unit, lat, opt);
  for (int z = 0; z < k; ++z)
    for (int y = 0; y < k; ++y)
      for (int x = 0; x < k; ++x) occ[(static_cast<std::size_t>(z) * k + y) * k + x] = g.get({x, y, z}, 0);
  return UnitShape::fromOccupancy(occ, k);
}

AssetIndex AssetIndex::build(const FutureDatabase& db, const ProjectConfig& cfg, int threads,
                             AssetIndexBuildReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<ClassTable> tables = allClassTables();
  AssetIndexBuildReport rep;
  rep.models = static_cast<int>(db.models().size());

  // Models whose category has a class in some room type.
  std::vector<IndexedAsset> todo;
  for (const FutureModel& m : db.models()) {
    IndexedAsset a;
    a.model_id = m.model_id;
    a.category = normaliseCategory(m.category);
    a.obj_path = fs::absolute(m.obj_path);
    for (const ClassTable& t : tables)
      if (auto c = t.classOf(m.category)) a.classes[t.roomType()] = *c;
    if (a.classes.empty()) {
      ++rep.unclassified;
      continue;
    }
    todo.push_back(std::move(a));
  }

  const int k = cfg.retrieve.asset_resolution;
  const VoxelizeOptions vopt = voxelizeOptions(cfg.voxel);
  std::vector<char> ok(todo.size(), 0);
  Progress progress("assets index", todo.size());
  {
    const int n = threadsOr(threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
    tbb::parallel_for(std::size_t(0), todo.size(), [&](std::size_t i) {
      IndexedAsset& a = todo[i];
      try {
        const auto mesh = db.loadMesh(a.model_id);
        Aabb b;
        a.shape = voxelizeUnitShape(*mesh, k, vopt, &b);
        if (b.empty() || a.shape.empty()) throw FormatError(a.obj_path.string() + ": empty mesh");
        a.centre = b.centre();
        a.half_size = 0.5f * b.extent();
        ok[i] = 1;
      } catch (const Error& e) {
        spdlog::warn("assets index: skipping {}: {}", a.model_id, e.what());
      }
      progress.step();
    });
  }
  progress.done();

  AssetIndex idx;
  idx.resolution_ = k;
  idx.key_ = assetIndexKey(cfg);
  idx.future_root_ = fs::absolute(db.root());
  idx.model_info_hash_ = fileHash(db.root() / "model_info.json");
  for (std::size_t i = 0; i < todo.size(); ++i) {
    if (ok[i])
      idx.assets_.push_back(std::move(todo[i]));
    else
      ++rep.failed;
  }
  rep.indexed = static_cast<int>(idx.assets_.size());
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = rep;
  return idx;
}

AssetIndex AssetIndex::fromAssets(std::vector<IndexedAsset> assets, int resolution, std::string key) {
  AssetIndex idx;
  idx.resolution_ = resolution;
  idx.key_ = std::move(key);
  for (const auto& a : assets) VOX_CHECK_EQ(a.shape.resolution, resolution);
  idx.assets_ = std::move(assets);
  return idx;
}

void AssetIndex::save(const fs::path& path) const {
  Json models = Json::array();
  for (const auto& a : assets_)
    models.push_back({{"model_id", a.model_id},
                      {"category", a.category},
                      {"classes", a.classes},
                      {"centre", vec3Json(a.centre)},
                      {"half_size", vec3Json(a.half_size)},
                      {"voxels", a.shape.points.size()}});
  const Json header = {{"format", "voxscene-asset-index"}, {"version", kIndexVersion},
                       {"resolution", resolution_},        {"key", key_},
                       {"future_root", future_root_.string()}, {"model_info_hash", model_info_hash_},
                       {"models", models}};
  const std::string h = header.dump();
  std::string bytes(kMagic, 8);
  const std::uint64_t n = h.size();
  bytes.append(reinterpret_cast<const char*>(&n), 8);
  bytes += h;
  const std::size_t cells = static_cast<std::size_t>(resolution_) * resolution_ * resolution_;
  for (const auto& a : assets_) {
    VOX_CHECK_EQ(a.shape.sq_dist.size(), cells);
    bytes.append(reinterpret_cast<const char*>(a.shape.sq_dist.data()), cells * sizeof(std::uint16_t));
  }
  Sha256 digest;
  digest.update(bytes.data() + 16, bytes.size() - 16);
  bytes += digest.hex();
  writeFileAtomic(path, bytes);
}

AssetIndex AssetIndex::load(const fs::path& path, const ProjectConfig& cfg) {
  const std::string where = "asset index " + path.string();
  if (!fs::exists(path))
    throw IoError(where + ": no such file (build it from a CAD folder: `voxscene assets index`)");
  const std::string bytes = readFileBytes(path);
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw FormatError(where + ": not an asset index (bad magic)");
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data() + 8, 8);
  if (n > bytes.size() - 16) throw FormatError(where + ": truncated header");
  const Json h = parseJson(bytes.substr(16, n), where);
  // Typed reads: nlohmann's get<> on a value of another type throws its own type_error,
  // which names neither the file nor the field.
  if (requireString(h, "format", where) != "voxscene-asset-index")
    throw FormatError(where + ": format is not voxscene-asset-index");
  const Json& version = requireKey(h, "version", where);
  if (!version.is_number_integer() || version.get<int>() != kIndexVersion)
    throw ConfigError(where + ": version " + version.dump() + ", this voxscene reads version " +
                      std::to_string(kIndexVersion) + " (with a checksum); rebuild it with `voxscene assets index`");
  if (bytes.size() < 16 + n + kDigestChars) throw FormatError(where + ": truncated (no checksum)");
  {
    Sha256 digest;
    digest.update(bytes.data() + 16, bytes.size() - 16 - kDigestChars);
    if (digest.hex() != bytes.substr(bytes.size() - kDigestChars))
      throw FormatError(where + ": SHA-256 mismatch (the file is corrupt; rebuild it with `voxscene assets index`)");
  }
  AssetIndex idx;
  const Json& res = requireKey(h, "resolution", where);
  if (!res.is_number_integer() || res.get<long long>() < 1 || res.get<long long>() > 147)
    throw FormatError(where + ": 'resolution' must be an integer in [1, 147], got " + res.dump());
  idx.resolution_ = res.get<int>();
  idx.key_ = requireString(h, "key", where);
  idx.future_root_ = requireString(h, "future_root", where);
  idx.model_info_hash_ = requireString(h, "model_info_hash", where);

  // Staleness: config, then the CAD folder.
  if (idx.key_ != assetIndexKey(cfg) || idx.resolution_ != cfg.retrieve.asset_resolution)
    throw ConfigError(where + ": stale, built with another config (resolution " + std::to_string(idx.resolution_) +
                      ", key " + idx.key_ + "; this config: resolution " +
                      std::to_string(cfg.retrieve.asset_resolution) + ", key " + assetIndexKey(cfg) +
                      "); rebuild it with `voxscene assets index`");
  const fs::path info = idx.future_root_ / "model_info.json";
  if (!fs::exists(info))
    throw ConfigError(where + ": stale, its CAD folder's " + info.string() + " is gone; rebuild the index");
  if (fileHash(info) != idx.model_info_hash_)
    throw ConfigError(where + ": stale, " + info.string() + " changed since the index was built; rebuild it");

  const Json& models = requireKey(h, "models", where);
  if (!models.is_array()) throw FormatError(where + ": 'models' must be a list");
  const std::size_t cells = static_cast<std::size_t>(idx.resolution_) * idx.resolution_ * idx.resolution_;
  if (bytes.size() != 16 + n + models.size() * cells * 2 + kDigestChars)
    throw FormatError(where + ": truncated (" + std::to_string(bytes.size()) + " bytes, expected " +
                      std::to_string(16 + n + models.size() * cells * 2 + kDigestChars) + ")");
  const char* grid = bytes.data() + 16 + n;
  idx.assets_.reserve(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) {
    const Json& m = models[i];
    const std::string w = where + ": models[" + std::to_string(i) + "]";
    IndexedAsset a;
    a.model_id = requireString(m, "model_id", w);
    requireSafeName(a.model_id, w + ".model_id");  // names the model's folder
    a.category = requireString(m, "category", w);
    const Json& classes = requireKey(m, "classes", w);
    if (!classes.is_object()) throw FormatError(w + ".classes: expected {room_type: class}, got " + classes.dump());
    for (auto c = classes.begin(); c != classes.end(); ++c) {
      if (!c.value().is_string())
        throw FormatError(w + ".classes." + c.key() + ": expected a class name, got " + c.value().dump());
      a.classes[c.key()] = c.value().get<std::string>();
    }
    a.centre = requireVec3(requireKey(m, "centre", w), w + ".centre");
    a.half_size = requireVec3(requireKey(m, "half_size", w), w + ".half_size");
    a.obj_path = idx.future_root_ / a.model_id / "raw_model.obj";
    std::vector<std::uint16_t> sq(cells);
    std::memcpy(sq.data(), grid + i * cells * 2, cells * 2);
    a.shape = UnitShape::fromSquaredDistances(std::move(sq), idx.resolution_);
    idx.assets_.push_back(std::move(a));
  }
  return idx;
}

Json toJson(const AssetIndexBuildReport& r) {
  return Json{{"models", r.models}, {"indexed", r.indexed}, {"unclassified", r.unclassified},
              {"failed", r.failed}, {"seconds", r.seconds}};
}

}  // namespace voxscene
