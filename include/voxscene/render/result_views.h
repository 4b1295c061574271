// The pictures a result folder gets once its models are retrieved (docs/formats.md §5):
// persp.png, the placed CAD models in perspective, and for shelves front.png, head on.
#pragma once

#include <filesystem>
#include <vector>

namespace voxscene {

// Renders those views of the result folder `dir` (size x size pixels) into it, each
// written atomically; returns the files written. `threads` <= 0: all hardware threads.
std::vector<std::filesystem::path> writeResultViews(const std::filesystem::path& dir, int size = 512, int threads = 0);

}  // namespace voxscene
