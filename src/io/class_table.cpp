#include "voxscene/io/class_table.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <set>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/util/data_dir.h"
#include "voxscene/util/text.h"

namespace voxscene {

const std::vector<std::string>& roomTypes() {
  static const std::vector<std::string> types = {"bedroom", "livingroom", "diningroom", "library", "shelf"};
  return types;
}

bool isRoomType(const std::string& room_type) {
  return std::find(roomTypes().begin(), roomTypes().end(), room_type) != roomTypes().end();
}

std::string roomTypeList() {
  std::string out;
  for (const auto& t : roomTypes()) out += (out.empty() ? "" : ", ") + t;
  return out;
}
namespace fs = std::filesystem;

fs::path configsDir() {
  const char* env = std::getenv("VOXSCENE_CONFIGS");
  if (env && *env) return fs::path(env);
  return dataDir() / "configs";
}

std::string normaliseCategory(const std::string& category) {
  std::string s = asciiLower(trimmed(category));
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 3, " / ") == 0) {
      out += '/';
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool roomTypeMatches(const std::string& dataset_type, const std::string& room_type) {
  const std::string t = asciiLower(dataset_type);
  const char* key = nullptr;
  if (room_type == "bedroom") key = "bed";
  else if (room_type == "livingroom") key = "living";
  else if (room_type == "diningroom") key = "dining";
  else if (room_type == "library") key = "library";
  else if (room_type == "shelf") key = "shelf";  // M3D-Shelf style scenes written by `synth`
  return key && t.find(key) != std::string::npos;
}

std::string snakeCase(const std::string& s) {
  std::string out;
  bool sep = false;
  for (unsigned char c : s) {
    if (std::isalnum(c)) {
      if (sep && !out.empty()) out += '_';
      sep = false;
      out += static_cast<char>(std::tolower(c));
    } else {
      sep = true;
    }
  }
  return out;
}

namespace {

std::set<std::string> tokens(const std::string& snake) {
  std::set<std::string> out;
  std::size_t b = 0;
  while (b < snake.size()) {
    std::size_t e = snake.find('_', b);
    if (e == std::string::npos) e = snake.size();
    std::string t = snake.substr(b, e - b);
    if (t.size() > 3 && t.back() == 's') t.pop_back();  // plural: "nightstands" ~ "nightstand"
    if (!t.empty()) out.insert(t);
    b = e + 1;
  }
  return out;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Similarity in [0, 2]: token overlap (Jaccard) + 1 - normalised edit distance.
double similarity(const std::string& a, const std::string& b) {
  const auto ta = tokens(a), tb = tokens(b);
  std::size_t common = 0;
  for (const auto& t : ta) common += tb.count(t);
  const std::size_t uni = ta.size() + tb.size() - common;
  const double jaccard = uni ? static_cast<double>(common) / static_cast<double>(uni) : 0.0;
  const std::size_t len = std::max(a.size(), b.size());
  const double edit = len ? 1.0 - static_cast<double>(editDistance(a, b)) / static_cast<double>(len) : 1.0;
  return jaccard + edit;
}

}  // namespace

ClassTable ClassTable::load(const std::string& room_type) {
  const fs::path dir = configsDir() / "classes";
  // Names only: a room type never selects a file outside the folder.
  const bool plain = !room_type.empty() &&
                     std::all_of(room_type.begin(), room_type.end(), [](unsigned char c) {
                       return std::isalnum(c) || c == '_' || c == '-';
                     });
  const fs::path path = dir / (room_type + ".json");
  std::error_code ec;
  if (!plain || !fs::is_regular_file(path, ec))
    throw ConfigError("unknown room type '" + room_type + "': no class table " + path.string() +
                      " (set VOXSCENE_CONFIGS to the configs folder if it moved)");
  return fromFile(path);
}

ClassTable ClassTable::fromFile(const fs::path& path) {
  const std::string file = path.string();
  Json j;
  try {
    j = readJsonFile(path);
  } catch (const Json::exception& e) {  // e.g. a number overflow, not a syntax error
    throw FormatError(file + ": " + e.what());
  }
  if (!j.is_object()) throw ConfigError(file + ": expected a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "room_type" && it.key() != "classes" && it.key() != "categories")
      throw ConfigError(file + ": unknown key '" + it.key() + "'");
  for (const char* key : {"room_type", "classes", "categories"})
    if (!j.contains(key)) throw ConfigError(file + ": missing key '" + key + "'");

  ClassTable t;
  if (!j["room_type"].is_string()) throw ConfigError(file + ": room_type: expected a string");
  t.room_type_ = j["room_type"].get<std::string>();

  const Json& classes = j["classes"];
  if (!classes.is_array() || classes.empty())
    throw ConfigError(file + ": classes: expected a non-empty list of names");
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const std::string where = file + ": classes[" + std::to_string(i) + "]";
    if (!classes[i].is_string() || classes[i].get<std::string>().empty())
      throw ConfigError(where + ": expected a non-empty string, got " + classes[i].dump());
    const std::string name = classes[i].get<std::string>();
    if (!t.class_index_.emplace(name, static_cast<int>(i)).second)
      throw ConfigError(where + ": duplicate class '" + name + "'");
    t.classes_.push_back(name);
    t.match_names_.emplace_back(snakeCase(name), name);
  }

  const Json& cats = j["categories"];
  if (!cats.is_object()) throw ConfigError(file + ": categories: expected an object");
  for (auto it = cats.begin(); it != cats.end(); ++it) {
    const std::string where = file + ": categories['" + it.key() + "']";
    if (!it.value().is_string())
      throw ConfigError(where + ": expected a class name, got " + it.value().dump());
    const std::string cls = it.value().get<std::string>();
    if (!t.class_index_.count(cls))
      throw ConfigError(where + ": class '" + cls + "' is not in classes");
    const std::string key = normaliseCategory(it.key());
    // Two spellings of one category must agree, else lookups would depend on key order.
    auto [pos, inserted] = t.categories_.emplace(key, cls);
    if (!inserted && pos->second != cls)
      throw ConfigError(where + ": normalises to '" + key + "', already mapped to '" + pos->second + "'");
    t.match_names_.emplace_back(snakeCase(it.key()), cls);
  }
  return t;
}

std::optional<std::string> ClassTable::classOf(const std::string& future_category) const {
  auto it = categories_.find(normaliseCategory(future_category));
  if (it == categories_.end()) return std::nullopt;
  return it->second;
}

int ClassTable::indexOf(const std::string& cls) const {
  auto it = class_index_.find(cls);
  return it == class_index_.end() ? -1 : it->second;
}

std::optional<std::string> ClassTable::matchClass(const std::string& name) const {
  if (indexOf(name) >= 0) return name;
  const std::string s = snakeCase(name);
  if (indexOf(s) >= 0) return s;
  if (auto c = classOf(name)) return c;
  for (const auto& [cand, cls] : match_names_)
    if (cand == s) return cls;
  return std::nullopt;
}

ClassTable::NearestClass ClassTable::nearestClass(const std::string& name) const {
  const std::string s = snakeCase(name);
  NearestClass best{classes_.empty() ? std::string() : classes_[0], -1.0};
  for (const auto& [cand, cls] : match_names_) {
    const double sim = similarity(s, cand);
    if (sim > best.similarity) best = {cls, sim};
  }
  return best;
}

bool hangsFromCeiling(const std::string& cls) {
  return cls.find("lamp") != std::string::npos &&
         (cls.find("ceiling") != std::string::npos || cls.find("pendant") != std::string::npos);
}

}  // namespace voxscene
