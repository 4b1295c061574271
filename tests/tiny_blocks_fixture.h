// The tiny 3D-FRONT fixture's one bedroom voxelized and cut into K = 16 blocks (all
// train), with the tiny model settings that the training tests share.
#pragma once

#include <catch2/catch.hpp>

#include <filesystem>

#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/blocks_job.h"
#include "voxscene/config.h"
#include "voxscene/io/json_io.h"
#include "voxscene/voxel/voxelize_job.h"

namespace voxscene::testing {

inline ProjectConfig tinyModelsConfig() {
  ProjectConfig cfg;
  cfg.block.size = 16;
  cfg.vqvae.base_channels = 8;
  cfg.vqvae.codebook_size = 16;
  cfg.vqvae.code_dim = 4;
  cfg.ldm.base_channels = 8;
  cfg.ldm.levels = 2;
  cfg.ldm.cond_channels = 8;
  cfg.ldm.timesteps = 50;
  cfg.ldm.sample_steps = 3;
  cfg.ldm.checkpoint_every = 2;
  cfg.ldm.log_every = 1;
  return cfg;
}

struct TinyBlocks {
  RoomBlockSource room;   // the voxelized room's objects
  BlocksJobResult blocks;
};

// root/rooms (the voxelized room) and root/blocks (its blocks, split train).
inline TinyBlocks makeTinyBlocks(const std::filesystem::path& root, const ProjectConfig& cfg) {
  namespace fs = std::filesystem;
  const fs::path tiny = fs::path(VOXSCENE_TEST_DATA) / "front_tiny";
  VoxelizeJobOptions vo;
  vo.front = tiny / "house.json";
  vo.future = tiny / "future";
  vo.out = root / "rooms";
  vo.config = cfg;
  REQUIRE(runVoxelizeJob(vo).rooms_written == 1);
  fs::path room_dir;
  for (const auto& e : fs::directory_iterator(root / "rooms"))
    if (e.is_directory()) room_dir = e.path();
  const RoomBlockSource room = readRoomObjects(room_dir);
  writeJsonFileAtomic(root / "splits.json", {{"train", {room.scene_id}}});
  BlocksJobOptions bo;
  bo.rooms = root / "rooms";
  bo.out = root / "blocks";
  bo.split_files = {root / "splits.json"};
  bo.config = cfg;
  const BlocksJobResult br = runBlocksJob(bo);
  REQUIRE(br.blocks >= 2);
  REQUIRE(BlockDataset::open(root / "blocks").classNames().back() == "structure");
  return {room, br};
}

// makeTinyBlocks, and `cfg` saved as root/cfg.json for the binary's --config.
inline TinyBlocks makeTinyRunInputs(const std::filesystem::path& root, const ProjectConfig& cfg) {
  TinyBlocks t = makeTinyBlocks(root, cfg);
  writeJsonFileAtomic(root / "cfg.json", configToJson(cfg));
  return t;
}

}  // namespace voxscene::testing
