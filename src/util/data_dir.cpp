#include "voxscene/util/data_dir.h"

#include <cstdlib>
#include <system_error>

namespace voxscene {
namespace fs = std::filesystem;

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

}  // namespace

fs::path dataDir() {
  if (const char* d = env("VOXSCENE_DATA_DIR")) return fs::path(d);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "voxscene";
    if (fs::is_directory(installed / "configs", ec)) return installed;
  }
  // The one place the source tree is named: a binary run from its build folder.
  return fs::path(VOXSCENE_SOURCE_DIR);
}

fs::path cacheDir() {
  if (const char* x = env("XDG_CACHE_HOME")) return fs::path(x) / "voxscene";
  if (const char* h = env("HOME")) return fs::path(h) / ".cache" / "voxscene";
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path(ec);
  return (ec ? fs::path("/tmp") : tmp) / "voxscene-cache";
}

}  // namespace voxscene
