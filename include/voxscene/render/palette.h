// Semantic colours of the renders (configs/palette.json): one sRGB colour a class over
// the union of the vocabularies (bedroom 21, living/dining/library 24, shelf 16; the
// shelf colours are the paper's), plus "background", "floor" and "structure".
//   {"format": "voxscene-palette", "version": 1,
//    "background": "#RRGGBB", "floor": "#RRGGBB", "structure": "#RRGGBB",
//    "fallback": "#RRGGBB", "classes": {"double_bed": "#RRGGBB", ...}}
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "voxscene/render/image.h"

namespace voxscene {

class Palette {
 public:
  // configsDir()/palette.json.
  static std::filesystem::path defaultPath();
  static Palette load(const std::filesystem::path& path = defaultPath());
  // Throws ConfigError naming `origin` and the key for unknown keys, wrong types, bad
  // hex colours, missing background/floor/structure/fallback/classes.
  static Palette fromJson(const nlohmann::json& j, const std::string& origin);

  Rgb8 background() const { return background_; }
  Rgb8 floor() const { return floor_; }
  Rgb8 structure() const { return structure_; }
  Rgb8 fallback() const { return fallback_; }
  // Colour of a class; "structure" gives structure(). A class with no colour gives
  // fallback() (a grey) and logs one warning per class name and palette.
  Rgb8 colour(const std::string& cls) const;
  bool has(const std::string& cls) const { return classes_.count(cls) || cls == "structure"; }
  const std::map<std::string, Rgb8>& classes() const { return classes_; }

 private:
  Rgb8 background_{255}, floor_{200}, structure_{90}, fallback_{158};
  std::map<std::string, Rgb8> classes_;
  // Names already warned about (colour() is const and cheap to copy around).
  std::shared_ptr<std::set<std::string>> warned_ = std::make_shared<std::set<std::string>>();
};

}  // namespace voxscene
