// The asset index of retrieval (`voxscene assets index`): every CAD model of a
// 3D-FUTURE-format folder whose category maps to a class of some room type, with
//  - its canonical bounding box (raw frame, metres): centre and half extents;
//  - its UnitShape: the box scaled per axis onto the unit cube (anisotropic: shapes are
//    compared independent of size and proportions) and voxelised at K_A^3 with
//    voxelizeMesh (the voxeliser options of the config), plus its exact squared
//    distance transform (uint16 per cell; 32^3 -> 64 KB).
//
// File: "VOXSIDX1" (8 bytes), uint64 little-endian header length, a JSON header
// {format, version, resolution, key, future_root, model_info_hash, models: [{model_id,
// category, classes: {room_type: class}, centre, half_size, voxels}]}, then per model
// in header order K^3 uint16 squared distances (occupied cells are the zeros).
//
// Staleness: `key` is a hash of what shapes the stored grids (K_A and the voxeliser
// options), `model_info_hash` the FNV-1a hash of the folder's model_info.json. Loading
// checks both and throws, naming the index file, when either differs.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/config.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/retrieve/unit_shape.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

class FutureDatabase;

struct IndexedAsset {
  std::string model_id;
  std::string category;                       // normalised 3D-FUTURE category
  std::map<std::string, std::string> classes; // room type -> class (room types that have one)
  std::filesystem::path obj_path;             // <future_root>/<model_id>/raw_model.obj
  glm::vec3 centre{0.f};                      // raw-frame bounding box centre, metres
  glm::vec3 half_size{0.f};                   // raw-frame bounding box half extents, metres
  UnitShape shape;                            // K_A^3, unit space
};

struct AssetIndexBuildReport {
  int models = 0;         // in model_info.json
  int indexed = 0;
  int unclassified = 0;   // category maps to no class of any room type
  int failed = 0;         // mesh missing, unreadable or empty (logged)
  double seconds = 0;
};

Json toJson(const AssetIndexBuildReport& r);

// The identity of what shaped the stored grids: K_A and the voxeliser options.
std::string assetIndexKey(const ProjectConfig& cfg);
// FNV-1a 64 of a file's bytes, hex. Throws IoError naming the file.
std::string fileHash(const std::filesystem::path& path);

// Scales `mesh`'s bounding box per axis onto the unit cube and voxelises it at K^3.
// `bounds` (optional) receives the raw bounding box. An axis thinner than 1 mm (a rug,
// a picture) is treated as 1 mm thick.
UnitShape voxelizeUnitShape(const Mesh& mesh, int resolution, const VoxelizeOptions& opt, Aabb* bounds = nullptr);

// Thread-safety: immutable once built or loaded; its const methods may be called from
// several threads at once.
class AssetIndex {
 public:
  // Indexes every model of `db` whose category maps to a class in one of the class
  // tables found in configsDir()/classes. `threads` <= 0: all hardware threads.
  static AssetIndex build(const FutureDatabase& db, const ProjectConfig& cfg, int threads = 0,
                          AssetIndexBuildReport* report = nullptr);
  // Throws IoError naming the file when it is missing or unreadable, FormatError when it
  // is not an index or truncated, ConfigError (stale) when its key differs from
  // assetIndexKey(cfg) or its CAD folder's model_info.json changed or is gone.
  static AssetIndex load(const std::filesystem::path& path, const ProjectConfig& cfg);
  // Written atomically.
  void save(const std::filesystem::path& path) const;

  int resolution() const { return resolution_; }
  const std::string& key() const { return key_; }
  const std::filesystem::path& futureRoot() const { return future_root_; }
  const std::string& modelInfoHash() const { return model_info_hash_; }
  const std::vector<IndexedAsset>& assets() const { return assets_; }

  // For tests: an index over inline assets (no CAD folder).
  static AssetIndex fromAssets(std::vector<IndexedAsset> assets, int resolution, std::string key = "");

 private:
  int resolution_ = 0;
  std::string key_;
  std::filesystem::path future_root_;
  std::string model_info_hash_;
  std::vector<IndexedAsset> assets_;
};

// Class of an asset for a room type: its stored class, else empty.
std::string assetClass(const IndexedAsset& a, const std::string& room_type);

}  // namespace voxscene
