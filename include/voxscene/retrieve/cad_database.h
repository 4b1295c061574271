// The CAD database a run retrieves from when the user names no index (`generate` without
// --retrieve, `demo`): a 3D-FUTURE-format folder and its asset index, made once and
// reused by every later run.
//
// The folder: the one named (--cad, else $VOXSCENE_CAD); else data/cad of the data folder
// when it has one, else <cache>/cad. Where neither exists it is imported from the
// installed Sweet Home 3D catalogs (about 6 s), into data/cad where the data folder is
// writable, else into the cache. The index: <cache>/index/<folder name>-<hash of its
// absolute path>-<index key>.vsidx, built when missing or stale (its CAD folder
// changed), about a minute for the ~800 catalog models on two cores.
#pragma once

#include <filesystem>
#include <string>

#include "voxscene/config.h"
#include "voxscene/retrieve/asset_index.h"

namespace voxscene {

struct CadDatabaseOptions {
  std::filesystem::path cad;       // named by the user; empty: $VOXSCENE_CAD, else the default
  int threads = 0;                 // for the index build; <= 0: all hardware threads
  // Where the defaults live (tests point them elsewhere); empty: dataDir()/data/cad,
  // cacheDir() and /usr/share/sweethome3d/furniture.
  std::filesystem::path shipped, cache, catalogs;
};

// The CAD folder, imported where missing. Throws ConfigError in one line naming what to
// install or give when there is none and no catalog to import from, or when a named
// folder exists but is not a CAD folder (no model_info.json).
std::filesystem::path ensureCadFolder(const CadDatabaseOptions& opt);

// The index of `folder` for retrieval under `cfg` (assetIndexKey): loaded from the cache,
// or built and saved there (atomically) where missing or stale; `file` (optional)
// receives its path. Read once: the index a run retrieves with.
AssetIndex loadCadIndex(const std::filesystem::path& folder, const ProjectConfig& cfg, const CadDatabaseOptions& opt,
                        std::filesystem::path* file = nullptr);

// Where that index is kept: under opt.cache, else cacheDir().
std::filesystem::path cadIndexPath(const std::filesystem::path& folder, const ProjectConfig& cfg,
                                   const CadDatabaseOptions& opt);

}  // namespace voxscene
