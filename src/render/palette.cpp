#include "voxscene/render/palette.h"

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

std::filesystem::path Palette::defaultPath() { return configsDir() / "palette.json"; }

Palette Palette::load(const std::filesystem::path& path) {
  Json j;
  try {
    j = readJsonFile(path);
  } catch (const FormatError& e) {
    throw ConfigError(e.what());
  }
  return fromJson(j, path.string());
}

Palette Palette::fromJson(const nlohmann::json& j, const std::string& origin) {
  if (!j.is_object()) throw ConfigError(origin + ": expected a JSON object");
  Palette p;
  auto colourKey = [&](const std::string& key) {
    auto it = j.find(key);
    if (it == j.end()) throw ConfigError(origin + ": missing key '" + key + "'");
    if (!it->is_string()) throw ConfigError(origin + ": " + key + ": expected \"#RRGGBB\", got " + it->dump());
    try {
      return parseHexColour(it->get<std::string>(), origin + ": " + key);
    } catch (const FormatError& e) {
      throw ConfigError(e.what());
    }
  };
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "format") {
      if (*it != "voxscene-palette") throw ConfigError(origin + ": format: expected \"voxscene-palette\"");
    } else if (k == "version") {
      if (*it != 1) throw ConfigError(origin + ": version: expected 1");
    } else if (k != "background" && k != "floor" && k != "structure" && k != "fallback" && k != "classes" &&
               k != "comment") {
      throw ConfigError(origin + ": unknown key '" + k + "'");
    }
  }
  p.background_ = colourKey("background");
  p.floor_ = colourKey("floor");
  p.structure_ = colourKey("structure");
  p.fallback_ = colourKey("fallback");
  auto cls = j.find("classes");
  if (cls == j.end() || !cls->is_object()) throw ConfigError(origin + ": classes: expected an object");
  for (auto it = cls->begin(); it != cls->end(); ++it) {
    if (!it->is_string()) throw ConfigError(origin + ": classes." + it.key() + ": expected \"#RRGGBB\"");
    try {
      p.classes_[it.key()] = parseHexColour(it->get<std::string>(), origin + ": classes." + it.key());
    } catch (const FormatError& e) {
      throw ConfigError(e.what());
    }
  }
  return p;
}

Rgb8 Palette::colour(const std::string& cls) const {
  auto it = classes_.find(cls);
  if (it != classes_.end()) return it->second;
  if (cls == "structure") return structure_;
  if (warned_->insert(cls).second)
    spdlog::warn("palette: no colour for class '{}', drawing it in the fallback grey {}", cls, toHex(fallback_));
  return fallback_;
}

}  // namespace voxscene
