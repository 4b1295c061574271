// manifest.json, the last file written into a result folder (docs/formats.md §5): the
// stages done and each file's size and SHA-256. Resume trusts a folder only when its
// manifest matches what is on disk, so a truncated layout.vdb, a scene killed between
// generation and retrieval, or a file edited afterwards is redone, never taken as done.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace voxscene {

// The stages a result folder goes through, in the manifest by these names.
inline constexpr const char* kStageGenerated = "generated";  // objects.json, layout.vdb
inline constexpr const char* kStageRendered = "rendered";    // topdown.png
inline constexpr const char* kStageRetrieved = "retrieved";  // assets in objects.json, scene.glb
inline constexpr const char* kStageViews = "views";          // persp.png (shelves: front.png)
inline constexpr const char* kStagePhysics = "physics";      // scene.xml, physics.json (simulate)

// Writes `dir`/manifest.json (atomically) over every regular file in `dir` but itself
// and the temporaries of atomic writes, with `stages` (kept in the order given,
// repeats dropped).
void writeResultManifest(const std::filesystem::path& dir, const std::vector<std::string>& stages);

struct ManifestCheck {
  bool ok = false;
  std::string detail;               // why not, naming the file
  std::vector<std::string> stages;  // where ok
};
// Whether `dir`/manifest.json parses and every file it lists is there with its size and
// digest, and no file is there that it does not list.
ManifestCheck verifyResultManifest(const std::filesystem::path& dir);

}  // namespace voxscene
