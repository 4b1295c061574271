// A whole room (or shelf) into the global instance grid G_o (Appendix A.1):
// structure first (everything outside the floor polygon up to the room height, plus
// structure meshes), then every object voxelised on the same lattice and written
// exclusively in order of decreasing bounding volume, so a contested voxel goes to the
// larger object and no voxel belongs to two instances.
#pragma once

#include <string>
#include <vector>

#include "voxscene/config.h"
#include "voxscene/geometry/aabb.h"
#include "voxscene/scene/room_scene.h"
#include "voxscene/voxel/instance_grid.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

struct RoomGridObject {
  int index = 0;              // position in RoomScene::objects; instance id = index + 1
  std::string category;
  std::string model_id;
  Box box;                    // ATISS box, room frame
  std::size_t solid_voxels = 0;  // voxelised alone
  std::size_t voxels = 0;        // kept after the exclusive write
};

struct RoomGrid {
  InstanceGrid grid;
  std::vector<RoomGridObject> objects;
  std::size_t structure_voxels = 0;
};

// Label of the walls/outside in the semantic grid (appended to the vocabulary).
inline const char* kStructureClass = "structure";

// `class_names`: the room type's vocabulary; an object or structure category not in it
// is a FormatError naming the scene and object. Objects without a mesh are skipped with
// a warning (voxels = 0). `threads` <= 0: all hardware threads. `extra_bounds` (room
// frame) also enlarges the grid: `generate` passes the anchors' boxes so that objects
// poking out of a shelf's body still have voxels to fill (rooms: that space is
// structure anyway, beyond the walls).
RoomGrid voxelizeRoom(const RoomScene& scene, const VoxelConfig& cfg, const std::vector<std::string>& class_names,
                      int threads = 0, const Aabb* extra_bounds = nullptr);

// The options of the per-object voxeliser from the config.
VoxelizeOptions voxelizeOptions(const VoxelConfig& cfg);

}  // namespace voxscene
