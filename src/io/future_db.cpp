#include "voxscene/io/future_db.h"

#include <mutex>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"

namespace voxscene {
namespace fs = std::filesystem;

struct FutureDatabase::Cache {
  std::mutex mutex;
  std::unordered_map<std::string, std::shared_ptr<const Mesh>> meshes;
  std::unordered_map<std::string, Aabb> bounds;
};

FutureDatabase::FutureDatabase(FutureDatabase&&) noexcept = default;
FutureDatabase& FutureDatabase::operator=(FutureDatabase&&) noexcept = default;
FutureDatabase::~FutureDatabase() = default;

namespace {
// A field that may be missing or null (-> empty) but otherwise must be a string.
std::string optionalString(const Json& entry, const char* key, const std::string& where) {
  auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return {};
  if (!it->is_string())
    throw FormatError(where + "." + key + ": expected a string or null, got " + it->dump());
  return it->get<std::string>();
}
}  // namespace

FutureDatabase FutureDatabase::open(const fs::path& root) {
  const fs::path info = root / "model_info.json";
  std::error_code ec;
  if (!fs::is_regular_file(info, ec))
    throw IoError("3D-FUTURE folder " + root.string() + ": no model_info.json (" + info.string() + ")");
  Json j;
  try {
    j = readJsonFile(info);
  } catch (const Json::exception& e) {  // e.g. a number overflow, not a syntax error
    throw FormatError(info.string() + ": " + e.what());
  }
  if (!j.is_array()) throw FormatError(info.string() + ": expected a JSON list of models");

  FutureDatabase db;
  db.root_ = root;
  db.cache_ = std::make_unique<Cache>();
  db.models_.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Json& e = j[i];
    const std::string where = info.string() + ": [" + std::to_string(i) + "]";
    if (!e.is_object()) throw FormatError(where + ": expected an object, got " + e.dump());
    auto id_it = e.find("model_id");
    if (id_it == e.end() || !id_it->is_string())
      throw FormatError(where + ".model_id: expected a string");
    FutureModel m;
    m.model_id = id_it->get<std::string>();
    requireSafeName(m.model_id, where + ".model_id");  // names the model's folder
    m.super_category = optionalString(e, "super-category", where);
    m.category = optionalString(e, "category", where);
    m.style = optionalString(e, "style", where);
    m.theme = optionalString(e, "theme", where);
    m.material = optionalString(e, "material", where);
    m.obj_path = root / m.model_id / "raw_model.obj";
    if (db.index_.count(m.model_id)) {
      spdlog::warn("{}: model_id '{}' repeated, keeping the first entry", where, m.model_id);
      continue;
    }
    db.index_.emplace(m.model_id, db.models_.size());
    db.models_.push_back(std::move(m));
  }
  return db;
}

const FutureModel* FutureDatabase::find(const std::string& id) const {
  auto it = index_.find(id);
  return it == index_.end() ? nullptr : &models_[it->second];
}

namespace {
Mesh readModelObj(const FutureModel& m) {
  std::error_code ec;
  if (!fs::is_regular_file(m.obj_path, ec))
    throw IoError("3D-FUTURE model '" + m.model_id + "': mesh not found: " + m.obj_path.string());
  try {
    return readObj(m.obj_path);
  } catch (const IoError& e) {
    throw IoError("3D-FUTURE model '" + m.model_id + "': " + e.what());
  } catch (const FormatError& e) {
    throw FormatError("3D-FUTURE model '" + m.model_id + "': " + e.what());
  }
}
}  // namespace

std::shared_ptr<const Mesh> FutureDatabase::loadMesh(const std::string& id) const {
  const FutureModel* m = find(id);
  if (!m) throw IoError("3D-FUTURE model '" + id + "' is not in " + (root_ / "model_info.json").string());
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    auto it = cache_->meshes.find(id);
    if (it != cache_->meshes.end()) return it->second;
  }
  // Parse outside the lock so threads loading different models do not wait on each
  // other; two threads racing on one model both parse it and the first insert wins.
  auto mesh = std::make_shared<const Mesh>(readModelObj(*m));
  std::lock_guard<std::mutex> lock(cache_->mutex);
  auto [it, inserted] = cache_->meshes.emplace(id, std::move(mesh));
  cache_->bounds.emplace(id, it->second->bounds());
  return it->second;
}

Aabb FutureDatabase::modelBounds(const std::string& id) const {
  const FutureModel* m = find(id);
  if (!m) throw IoError("3D-FUTURE model '" + id + "' is not in " + (root_ / "model_info.json").string());
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    auto it = cache_->bounds.find(id);
    if (it != cache_->bounds.end()) return it->second;
  }
  const Aabb b = readModelObj(*m).bounds();
  std::lock_guard<std::mutex> lock(cache_->mutex);
  cache_->bounds.emplace(id, b);
  return b;
}

}  // namespace voxscene
