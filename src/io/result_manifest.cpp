#include "voxscene/io/result_manifest.h"

#include <algorithm>
#include <map>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/util/checksum.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "manifest.json";
constexpr const char* kManifestFormat = "voxscene-manifest";

// The files a manifest covers, sorted by name.
std::vector<fs::path> coveredFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n == kManifest || isTemporaryName(n) || !e.is_regular_file()) continue;
    files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

void writeResultManifest(const fs::path& dir, const std::vector<std::string>& stages) {
  Json files = Json::object();
  for (const auto& f : coveredFiles(dir))
    files[f.filename().string()] = {{"bytes", fs::file_size(f)}, {"sha256", sha256File(f)}};
  std::vector<std::string> done;
  for (const auto& s : stages)
    if (std::find(done.begin(), done.end(), s) == done.end()) done.push_back(s);
  writeJsonFileAtomic(dir / kManifest,
                      Json{{"format", kManifestFormat}, {"version", 1}, {"stages", done}, {"files", files}});
}

ManifestCheck verifyResultManifest(const fs::path& dir) {
  ManifestCheck c;
  const fs::path file = dir / kManifest;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    c.detail = "no manifest.json (the folder was not finished)";
    return c;
  }
  try {
    const Json j = readJsonFile(file);
    if (!j.is_object() || j.value("format", "") != kManifestFormat || j.value("version", 0) != 1)
      throw FormatError(file.string() + ": not a voxscene-manifest of version 1");
    const Json& files = requireKey(j, "files", file.string());
    const Json& stages = requireKey(j, "stages", file.string());
    if (!files.is_object() || !stages.is_array()) throw FormatError(file.string() + ": files or stages mistyped");
    std::map<std::string, fs::path> on_disk;
    for (const auto& f : coveredFiles(dir)) on_disk[f.filename().string()] = f;
    for (const auto& [name, entry] : files.items()) {
      auto it = on_disk.find(name);
      if (it == on_disk.end()) throw FormatError(name + " is missing");
      if (!entry.is_object() || !entry.contains("bytes") || !entry.contains("sha256"))
        throw FormatError(file.string() + ": files." + name + " mistyped");
      if (fs::file_size(it->second) != entry["bytes"].get<std::uintmax_t>())
        throw FormatError(name + " has " + std::to_string(fs::file_size(it->second)) + " bytes, the manifest says " +
                          entry["bytes"].dump() + " (truncated or changed)");
      if (sha256File(it->second) != entry["sha256"].get<std::string>())
        throw FormatError(name + " does not match its SHA-256 in manifest.json (changed after it was written)");
      on_disk.erase(it);
    }
    if (!on_disk.empty()) throw FormatError(on_disk.begin()->first + " is not in manifest.json (written after it)");
    for (const auto& s : stages) {
      if (!s.is_string()) throw FormatError(file.string() + ": stages: expected strings");
      c.stages.push_back(s.get<std::string>());
    }
  } catch (const Error& e) {
    c.detail = e.what();
    return c;
  } catch (const Json::exception& e) {
    c.detail = file.string() + ": " + e.what();
    return c;
  }
  c.ok = true;
  return c;
}

}  // namespace voxscene
