// OpenVDB files of the project (docs/formats.md §5 `layout.vdb`, and `voxelize` outputs).
//
// An instance grid is written as two grids over the lattice indices:
//  - "instance": Int32, background 0; active where not free (i+1 objects, -1 structure);
//  - "semantic": Int32, background -1; the class index into the `class_names` metadata.
// The VDB transform maps VDB index ijk to the centre of lattice voxel ijk (voxel size
// s, translation origin + s/2), so vdb_print shows room-frame metres. Grid metadata:
// voxel_size (float), origin (vec3s: room-frame position of lattice index 0's min
// corner), grid_lo / grid_dims (vec3i: the dense box), class_names (JSON array string),
// plus any `extra` string entries (scene_id, room_type, ...).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

// Written atomically.
void writeInstanceGridVdb(const std::filesystem::path& path, const InstanceGrid& grid,
                          const std::map<std::string, std::string>& extra = {});
// Throws IoError / FormatError naming the file and the missing grid or metadata.
InstanceGrid readInstanceGridVdb(const std::filesystem::path& path,
                                 std::map<std::string, std::string>* extra = nullptr);

// One occupancy grid ("occupancy": Bool, active = solid) for `voxelize-mesh`.
void writeOccupancyVdb(const std::filesystem::path& path, const OccupancyGrid& occ, const Lattice& lattice);
OccupancyGrid readOccupancyVdb(const std::filesystem::path& path, Lattice* lattice = nullptr);

}  // namespace voxscene
