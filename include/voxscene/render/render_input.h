// What `voxscene render SCENE` accepts, as RenderScenes:
//  - a 3D-FRONT house JSON (needs `future` and `room_type`): one scene a room of that type;
//  - a result folder (docs/formats.md §5) or its objects.json ("format": "voxscene-result");
//  - an anchors file (docs/formats.md §4, "format": "voxscene-anchors"): one scene each, the
//    anchors drawn as their boxes, structure meshes fitted to their boxes;
//  - a voxel grid: a .vdb of voxel/vdb_io.h (grid.vdb of `voxelize`, layout.vdb of a
//    result), or a `voxelize` room folder (grid.vdb + objects.json "voxscene-room-grid").
//    Floor polygon and height come from an objects.json beside the grid when there is
//    one (either format has `floor` and `height`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/render/render_scene.h"

namespace voxscene {

enum class RenderInputKind { kFrontHouse, kResultFolder, kAnchors, kVoxelGrid };
const char* toString(RenderInputKind k);

struct RenderInputOptions {
  std::filesystem::path future;  // 3D-FUTURE folder (3D-FRONT input only)
  std::string room_type;         // bedroom|livingroom|diningroom|library|shelf (3D-FRONT input only)
  int room = -1;                 // 3D-FRONT / anchors: only the room (scene) of this index (-1: all)
  ResultRenderOptions result;
  GridRenderOptions grid;
};

// Which kind `path` is (by suffix, folder content and the JSON "format" key).
// Throws IoError when it does not exist or is none of them.
RenderInputKind detectRenderInput(const std::filesystem::path& path);

// A folder that is none of the kinds above but holds such inputs one level down (a
// folder of result folders, of `voxelize` room folders, of house JSONs): those, sorted
// by name. Anything else: {path} (detectRenderInput then says what is wrong with it).
std::vector<std::filesystem::path> expandRenderInputs(const std::filesystem::path& path);

// The scenes to render. Throws ConfigError for a 3D-FRONT house without future or
// room type, or a room index out of range; IoError / FormatError from the readers.
std::vector<RenderScene> loadRenderScenes(const std::filesystem::path& path, const RenderInputOptions& opt);

}  // namespace voxscene
