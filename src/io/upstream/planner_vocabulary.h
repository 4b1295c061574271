// A planner's own names (configs/upstream/<planner>.json, docs/formats.md §4): the room
// types its prompts name, the fixed pixel scale of its released files by room type, and
// its categories that are no class of ours, each mapped to a class or to none (null).
// Categories go by table, never by spelling: a near miss is only named in the reason.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "voxscene/io/class_table.h"

namespace voxscene::upstream {

struct CategoryMatch {
  std::optional<std::string> cls;  // the class, or nullopt
  std::string reason;              // where cls is nullopt: why, naming the table
};

struct PlannerVocabulary {
  std::filesystem::path file;  // empty names: the planner has no file
  std::map<std::string, std::string> room_types;  // lower-cased prompt name -> room type
  std::map<std::string, double> px_per_metre;     // room type -> pixels per metre
  // room type -> snake_case name -> class (nullopt: no class of this room type)
  std::map<std::string, std::map<std::string, std::optional<std::string>>> categories;

  // configsDir()/upstream/<planner>.json; no file gives an empty vocabulary. Throws
  // ConfigError naming the file and key for a malformed one (a class not in the room
  // type's vocabulary included).
  static PlannerVocabulary load(const std::string& planner);

  std::optional<std::string> roomType(const std::string& prompt_name) const;
  std::optional<double> fixedScale(const std::string& room_type) const;
  // The class `name` stands for in `table`'s room type: ClassTable::matchClass, then this
  // planner's synonyms; else nullopt with the reason.
  CategoryMatch match(const ClassTable& table, const std::string& name) const;
};

}  // namespace voxscene::upstream
