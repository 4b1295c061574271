// `voxscene blocks`: every object of every room folder of `voxscene voxelize`
// (grid.vdb + objects.json) becomes a canonical local block (blocks/local_block.h,
// shift 0) in the sharded cache of blocks/block_shard.h.
//
// Shards: the rooms (sorted by folder name) are dealt to shards in order, a shard
// closing once it holds >= blocks_per_shard blocks, so the plan depends only on the
// rooms and their objects.json. Resume: a shard whose shard-NNNNN.json lists the same
// rooms and block config is kept and its rooms are not read again; index.json is
// rebuilt from all shards at the end (atomically). A room that cannot be read (missing
// grid.vdb, bad objects.json) stops the run with an error naming the file; the shards
// finished before it are kept for the next run. Objects with no voxel in G_o
// (objects.json "voxels": 0, e.g. a missing mesh) get no block.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/blocks/local_block.h"
#include "voxscene/config.h"
#include "voxscene/io/json_fwd.h"
#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

// One room folder read back: the grid and its objects.json sidecar.
struct RoomBlockSource {
  struct Object {
    int index = 0;          // instance index + 1 in the grid
    std::string category;
    Box box;                // ATISS box, room frame
    std::size_t voxels = 0; // voxels kept in G_o
  };
  std::filesystem::path folder;
  std::string scene_id;
  InstanceGrid grid;
  std::vector<Object> objects;
};

// Reads only objects.json (planning); FormatError / IoError name the file and field.
RoomBlockSource readRoomObjects(const std::filesystem::path& folder);
// Reads objects.json and grid.vdb.
RoomBlockSource readRoomBlockSource(const std::filesystem::path& folder);
// The block of room.objects[i]; throws FormatError naming objects.json if i is out
// of range.
LocalBlock extractObjectBlock(const RoomBlockSource& room, std::size_t i, const LocalBlockOptions& opt);

struct BlocksJobOptions {
  std::filesystem::path rooms;       // folder of room folders
  std::filesystem::path out;
  // splits.json files of `synth` (optional; several when the rooms mix room types of
  // one vocabulary, e.g. living and dining rooms).
  std::vector<std::filesystem::path> split_files;
  ProjectConfig config;
  int blocks_per_shard = 256;
};

struct BlocksJobResult {
  std::size_t rooms = 0, rooms_read = 0;  // rooms planned; rooms read (not in kept shards)
  std::size_t blocks = 0, blocks_written = 0, objects_empty = 0;
  std::size_t shards = 0, shards_written = 0, shards_kept = 0;
  std::uint64_t bytes = 0, bytes_written = 0;                 // shard bytes
  std::size_t blocks_clipped = 0;  // target reaches the block's outer layer (object larger than K s)
  std::uint64_t voxels_free = 0, voxels_context = 0, voxels_target = 0;  // over all blocks
  double seconds = 0;
};

BlocksJobResult runBlocksJob(const BlocksJobOptions& opt);

// The counts, MB, rates and voxel shares `voxscene blocks` prints.
Json toJson(const BlocksJobResult& r);

}  // namespace voxscene
