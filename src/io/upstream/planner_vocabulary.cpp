#include "io/upstream/planner_vocabulary.h"

#include <cmath>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/util/text.h"

namespace voxscene::upstream {
namespace fs = std::filesystem;

namespace {

const Json& objectKey(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_object()) throw ConfigError(where + ": " + key + ": expected an object");
  return j[key];
}

}  // namespace

PlannerVocabulary PlannerVocabulary::load(const std::string& planner) {
  PlannerVocabulary v;
  const fs::path file = configsDir() / "upstream" / (planner + ".json");
  std::error_code ec;
  if (!fs::exists(file, ec)) return v;  // a planner without its own names
  v.file = file;
  const std::string w = v.file.string();
  const Json j = readJsonFile(v.file);
  if (!j.is_object()) throw ConfigError(w + ": expected an object");
  for (const auto& [name, type] : objectKey(j, "room_types", w).items()) {
    if (!type.is_string() || !isRoomType(type.get<std::string>()))
      throw ConfigError(w + ": room_types." + name + ": expected one of " + roomTypeList());
    v.room_types[asciiLower(trimmed(name))] = type.get<std::string>();
  }
  for (const auto& [type, ppm] : objectKey(j, "px_per_metre", w).items()) {
    if (!isRoomType(type)) throw ConfigError(w + ": px_per_metre." + type + ": not a room type (" + roomTypeList() + ")");
    if (!ppm.is_number() || !(ppm.get<double>() > 0) || !std::isfinite(ppm.get<double>()))
      throw ConfigError(w + ": px_per_metre." + type + ": expected a positive number");
    v.px_per_metre[type] = ppm.get<double>();
  }
  for (const auto& [type, names] : objectKey(j, "categories", w).items()) {
    if (!isRoomType(type)) throw ConfigError(w + ": categories." + type + ": not a room type (" + roomTypeList() + ")");
    if (!names.is_object()) throw ConfigError(w + ": categories." + type + ": expected an object");
    const ClassTable table = ClassTable::load(type);
    auto& map = v.categories[type];
    for (const auto& [name, cls] : names.items()) {
      const std::string key = w + ": categories." + type + "." + name;
      if (cls.is_null()) {
        map[snakeCase(name)] = std::nullopt;
      } else if (cls.is_string() && table.indexOf(cls.get<std::string>()) >= 0) {
        map[snakeCase(name)] = cls.get<std::string>();
      } else {
        throw ConfigError(key + ": expected null or a " + type + " class, got " + cls.dump());
      }
    }
  }
  return v;
}

std::optional<std::string> PlannerVocabulary::roomType(const std::string& name) const {
  auto it = room_types.find(asciiLower(trimmed(name)));
  if (it == room_types.end()) return std::nullopt;
  return it->second;
}

std::optional<double> PlannerVocabulary::fixedScale(const std::string& room_type) const {
  auto it = px_per_metre.find(room_type);
  if (it == px_per_metre.end()) return std::nullopt;
  return it->second;
}

CategoryMatch PlannerVocabulary::match(const ClassTable& table, const std::string& name) const {
  if (auto c = table.matchClass(name)) return {c, ""};
  const std::string rel = file.filename().string();
  if (auto t = categories.find(table.roomType()); t != categories.end())
    if (auto it = t->second.find(snakeCase(name)); it != t->second.end()) {
      if (it->second) return {it->second, ""};
      return {std::nullopt, "category '" + name + "' has no " + table.roomType() + " class (configs/upstream/" + rel +
                                " maps it to none)"};
    }
  const auto near = table.nearestClass(name);
  std::string why = "unknown category '" + name + "': no " + table.roomType() + " class";
  if (!file.empty()) why += " and not in configs/upstream/" + rel;
  if (near.similarity >= ClassTable::kMinSimilarity) why += " (nearest class by spelling: '" + near.cls + "')";
  return {std::nullopt, why};
}

}  // namespace voxscene::upstream
