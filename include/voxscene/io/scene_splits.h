// splits.json of `voxscene synth` (docs/formats.md): {"train": [scene ids], "val": [...],
// "test": [...]}, read once with one set of checks for every command that takes
// --split-file (blocks, generate).
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace voxscene {

// scene id -> "train" | "val" | "test". Throws FormatError naming the file and split for
// a split that is not an array of strings, or a scene in two splits.
std::map<std::string, std::string> readSceneSplits(const std::filesystem::path& file);

}  // namespace voxscene
