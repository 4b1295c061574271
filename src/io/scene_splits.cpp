#include "voxscene/io/scene_splits.h"

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

std::map<std::string, std::string> readSceneSplits(const std::filesystem::path& file) {
  const Json s = readJsonFile(file);
  if (!s.is_object()) throw FormatError(file.string() + ": expected an object of splits (train, val, test)");
  std::map<std::string, std::string> split_of;
  for (const char* name : {"train", "val", "test"}) {
    if (!s.contains(name)) continue;
    if (!s[name].is_array()) throw FormatError(file.string() + "." + name + ": expected an array of scene ids");
    for (const auto& id : s[name]) {
      if (!id.is_string()) throw FormatError(file.string() + "." + name + ": expected scene id strings");
      const auto [it, added] = split_of.emplace(id.get<std::string>(), name);
      if (!added && it->second != name)
        throw FormatError(file.string() + "." + name + ": scene '" + it->first + "' is also in split '" + it->second +
                          "'");
    }
  }
  return split_of;
}

}  // namespace voxscene
