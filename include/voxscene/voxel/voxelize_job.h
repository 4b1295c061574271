// `voxscene voxelize` as a library call: 3D-FRONT houses + 3D-FUTURE folder -> one
// output folder per room: grid.vdb (voxel/vdb_io.h), objects.json (the sidecar: the
// objects with class, model id, ATISS box and voxel counts) and config.json (resolved).
// Each room folder is written under a temporary name and renamed into place; a room
// whose folder exists is skipped (resume) unless `overwrite`.
#pragma once

#include <filesystem>
#include <string>

#include "voxscene/config.h"

namespace voxscene {

struct VoxelizeJobOptions {
  std::filesystem::path front;   // a house JSON or a folder of them
  std::filesystem::path future;  // the 3D-FUTURE-format model folder
  std::string room_type = "bedroom";
  std::filesystem::path out;
  ProjectConfig config;
  int threads = 0;
  bool overwrite = false;
};

struct VoxelizeJobResult {
  int houses = 0;
  int rooms_written = 0;
  int rooms_existing = 0;  // skipped: already there
  int rooms_failed = 0;    // logged with the reason
  int houses_failed = 0;   // unreadable house files, logged with the reason
  std::size_t objects = 0, objects_skipped = 0;
};

VoxelizeJobResult runVoxelizeJob(const VoxelizeJobOptions& opt);

}  // namespace voxscene
