#include "voxscene/retrieve/cad_database.h"

#include <cstdlib>
#include <system_error>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "voxscene/assets/sh3d_import.h"
#include "voxscene/error.h"
#include "voxscene/io/future_db.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/util/data_dir.h"
#include "voxscene/util/random.h"

namespace voxscene {

namespace fs = std::filesystem;

namespace {

bool isCadFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "model_info.json", ec);
}

// Imports the installed catalogs into `dir` (about 6 s for the five of Debian's package).
void importCatalogs(const fs::path& dir, const CadDatabaseOptions& opt) {
  const fs::path from = opt.catalogs.empty() ? fs::path(kSh3dFurnitureDir) : opt.catalogs;
  const std::vector<fs::path> catalogs = sh3dCatalogsIn(from);
  if (catalogs.empty())
    throw ConfigError("no CAD database: " + dir.string() + " has none and " + from.string() +
                      " has no Sweet Home 3D catalog to make one from; install sweethome3d-furniture "
                      "(apt-get install sweethome3d-furniture), or give --cad DIR, --retrieve INDEX or --no-retrieve");
  spdlog::info("CAD database: importing {} Sweet Home 3D catalogs from {} into {} (once; later runs reuse it)",
               catalogs.size(), from.string(), dir.string());
  Sh3dImportOptions io;
  io.out_dir = dir;
  io.classes = readSh3dClassTable(defaultSh3dClassTablePath());
  importSh3dCatalogs(catalogs, io);
}

fs::path cacheOf(const CadDatabaseOptions& opt) { return opt.cache.empty() ? cacheDir() : opt.cache; }

}  // namespace

fs::path ensureCadFolder(const CadDatabaseOptions& opt) {
  fs::path named = opt.cad;
  if (named.empty())
    if (const char* env = std::getenv("VOXSCENE_CAD"); env && *env) named = env;
  if (!named.empty()) {
    std::error_code ec;
    if (isCadFolder(named)) return named;
    if (fs::exists(named, ec))
      throw ConfigError("CAD folder " + named.string() + " has no model_info.json (not a 3D-FUTURE-format folder; " +
                        "`voxscene assets import-sh3d --out DIR` makes one)");
    importCatalogs(named, opt);
    return named;
  }
  const fs::path shipped = opt.shipped.empty() ? dataDir() / "data" / "cad" : opt.shipped;
  const fs::path cached = cacheOf(opt) / "cad";
  if (isCadFolder(shipped)) return shipped;
  if (isCadFolder(cached)) return cached;
  // An installed, read-only share/voxscene: the import goes to the user's cache.
  const fs::path parent = shipped.parent_path();
  const fs::path dir = access(parent.c_str(), W_OK) == 0 ? shipped : cached;
  importCatalogs(dir, opt);
  return dir;
}

fs::path cadIndexPath(const fs::path& folder, const ProjectConfig& cfg, const CadDatabaseOptions& opt) {
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(fs::absolute(folder), ec);
  if (ec) abs = fs::absolute(folder);
  const std::string name = abs.filename().empty() ? "cad" : abs.filename().string();
  const std::string hash = fmt::format("{:016x}", fnv1a64(abs.string()));
  return cacheOf(opt) / "index" / (name + "-" + hash.substr(0, 8) + "-" + assetIndexKey(cfg) + ".vsidx");
}

AssetIndex loadCadIndex(const fs::path& folder, const ProjectConfig& cfg, const CadDatabaseOptions& opt,
                        fs::path* file_out) {
  const fs::path file = cadIndexPath(folder, cfg, opt);
  if (file_out) *file_out = file;
  if (fs::exists(file)) {
    try {
      return AssetIndex::load(file, cfg);
    } catch (const Error& e) {
      spdlog::info("CAD database: rebuilding the index ({})", e.what());
    }
  }
  spdlog::info("CAD database: indexing {} into {} (once; later runs reuse it)", folder.string(), file.string());
  fs::create_directories(file.parent_path());
  AssetIndexBuildReport rep;
  AssetIndex index = AssetIndex::build(FutureDatabase::open(folder), cfg, opt.threads, &rep);
  index.save(file);
  spdlog::info("CAD database: {} of {} models indexed in {:.1f} s", rep.indexed, rep.models, rep.seconds);
  return index;
}

}  // namespace voxscene
