// `scene.glb` of a result folder (docs/formats.md §5): every placed object with a retrieved
// asset as one node named "<index>_<category>" whose mesh is already in the room frame
// (identity node transform, MTL colours as base colours), each structure mesh as
// "structure_<i>", and the floor polygon as "floor" (at y = 0).
#pragma once

#include <cstddef>
#include <filesystem>

namespace voxscene {

struct SceneExportReport {
  std::size_t objects = 0;    // object nodes written
  std::size_t skipped = 0;    // placed objects without an asset
  std::size_t structure = 0;  // structure nodes written
  bool floor = false;
};

// Reads `<dir>/objects.json` and the asset meshes it names, writes `<dir>/scene.glb`
// atomically. Throws IoError naming the file when objects.json or an asset mesh is
// missing, FormatError for malformed objects.json.
SceneExportReport exportSceneGlb(const std::filesystem::path& dir);

}  // namespace voxscene
