// A 3D-FUTURE-format CAD folder (docs/formats.md §3): `<root>/model_info.json`, a JSON list
// of {model_id, super-category, category, style, theme, material} (any value may be
// null; extra keys such as name, creator, licence are allowed), and one
// `<root>/<model_id>/raw_model.obj` a model (metres, Y-up, canonical frame).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/mesh.h"

namespace voxscene {

struct FutureModel {
  std::string model_id;
  std::string super_category;  // empty where null
  std::string category;        // as written (not normalised); empty where null
  std::string style, theme, material;
  std::filesystem::path obj_path;  // <root>/<model_id>/raw_model.obj (may not exist)
};

class FutureDatabase {
 public:
  // Reads `<root>/model_info.json`. Throws IoError when it cannot be read, FormatError
  // naming the file (and line/column) on a syntax error, and naming the file and entry
  // index for an entry that is not an object, lacks a string model_id, has a model_id
  // that is not a plain folder name, or a non-string, non-null field. A repeated
  // model_id keeps the first entry (with a warning). OBJ files are not touched here.
  static FutureDatabase open(const std::filesystem::path& root);

  FutureDatabase(FutureDatabase&&) noexcept;
  FutureDatabase& operator=(FutureDatabase&&) noexcept;
  ~FutureDatabase();

  const std::filesystem::path& root() const { return root_; }
  // The models in file order.
  const std::vector<FutureModel>& models() const { return models_; }
  // nullptr when the id is not in model_info.json.
  const FutureModel* find(const std::string& id) const;

  // The raw model (raw frame), read once and shared; safe to call from several threads.
  // Throws IoError naming the id (and path) when the id is unknown or its OBJ is
  // missing, FormatError naming the id and path when the OBJ cannot be parsed.
  std::shared_ptr<const Mesh> loadMesh(const std::string& id) const;
  // Bounding box of the raw model's used vertices, without keeping the mesh around
  // (uses the mesh cache when that model is already loaded). Same errors as loadMesh.
  Aabb modelBounds(const std::string& id) const;

 private:
  FutureDatabase() = default;
  struct Cache;  // mutex + caches, behind a pointer so the database stays movable

  std::filesystem::path root_;
  std::vector<FutureModel> models_;
  std::unordered_map<std::string, std::size_t> index_;
  std::unique_ptr<Cache> cache_;
};

}  // namespace voxscene
