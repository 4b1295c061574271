// Where the shipped files live, for a binary in its build tree and an installed one
// alike (`cmake --install build --prefix P` puts them under P/share/voxscene).
#pragma once

#include <filesystem>

namespace voxscene {

// The root of configs/, data/models/ and data/examples/: $VOXSCENE_DATA_DIR when set
// (and not empty); else <folder of the running binary>/../share/voxscene when it holds
// configs/ (an installed binary); else the source tree the binary was built from.
std::filesystem::path dataDir();

// What the program makes once and keeps for the user (the demo's CAD import, when the
// data folder has none and is not writable): $XDG_CACHE_HOME/voxscene, else
// $HOME/.cache/voxscene, else <temp>/voxscene-cache.
std::filesystem::path cacheDir();

}  // namespace voxscene
