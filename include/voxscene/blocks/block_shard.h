// The on-disk block cache the trainers stream (`voxscene blocks` writes it).
//
// Folder layout:
//   index.json           {"format": "voxscene-blocks", "version": 1,
//                         "config": {"size": K, "voxel_size": s, "sdf_truncation": T},
//                         "class_names": [...], "rooms": DIR,
//                         "shards": [{"file", "blocks", "bytes", "rooms": [scene_id...]}],
//                         "blocks": [{"shard", "offset", "bytes", "scene_id", "object",
//                                     "instance", "category", "class", "box": {"position",
//                                     "size", "angle"}, "split"}]}
//   shard-00000.vxb      concatenated block records, written atomically (one file)
//   shard-00000.json     that shard's part of the index (resume), written after it
//
// A block record (little-endian):
//   "VXBK", u16 version (1), u16 K, i32 target instance,
//   u16 palette size P, P x (i32 instance, i16 class)   -- the distinct (instance, class)
//       pairs of the block, in order of first appearance;
//   channel "palette index" (K^3 bytes), channel "sdf_sq" (K^3 int8, LocalBlock::sdf_sq),
//       each as u8 mode (0 raw, 1 run-length: pairs of value byte and LEB128 run-1),
//       u32 length, bytes -- whichever mode is smaller;
//   u32 FNV-1a of all preceding bytes of the record.
// The state τ is not stored: it follows from the instance (0 free, target 2, else 1).
// Classes and instances are piecewise constant along x rows, and the SDF saturates at
// ±T^2 away from the surface, so run-length coding keeps a K = 32 block at a few KB
// (the `blocks` command reports the measured mean). Decoding is bit-exact.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "voxscene/blocks/local_block.h"
#include "voxscene/geometry/box.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

struct BlockSetConfig {
  int size = 32;            // K
  float voxel_size = 0.f;   // s, metres (of G_o and of the blocks)
  int sdf_truncation = 4;   // T, voxels
};

// One index entry.
struct BlockRecord {
  int shard = 0;
  std::uint64_t offset = 0;  // bytes into the shard file
  std::uint32_t bytes = 0;   // record length
  std::string scene_id;
  int object = 0;            // object index in the room (instance object + 1)
  std::string category;
  int cls = -1;              // class index into the room's class_names (-1 unknown)
  Box box;                   // ATISS box, room frame
  std::string split;         // train | val | test, or "" without a split file
};

Json blockRecordToJson(const BlockRecord& r);
BlockRecord blockRecordFromJson(const Json& j, const std::string& where);
Json blockSetConfigToJson(const BlockSetConfig& c);
BlockSetConfig blockSetConfigFromJson(const Json& j, const std::string& where);

// Record bytes of one block (format above), and back. decodeBlock throws FormatError
// naming `where` (file and offset) on a bad magic, truncation or checksum.
std::string encodeBlock(const LocalBlock& block);
LocalBlock decodeBlock(const char* data, std::size_t n, const std::string& where);

std::string shardFileName(int shard);  // "shard-00000.vxb"

// Collects the records of one shard in memory; commit() writes the file atomically.
class BlockShardWriter {
 public:
  BlockShardWriter(std::filesystem::path file, int shard) : file_(std::move(file)), shard_(shard) {}
  // Appends `block`; fills meta.shard / offset / bytes and returns it.
  BlockRecord add(const LocalBlock& block, BlockRecord meta);
  std::size_t bytes() const { return data_.size(); }
  void commit() const;

 private:
  std::filesystem::path file_;
  int shard_;
  std::string data_;
};

// Random-access reader over a block folder (index.json + shards). read() is
// thread-safe (pread on descriptors opened once).
class BlockDataset {
 public:
  // Throws IoError / FormatError naming index.json or the shard at fault.
  static BlockDataset open(const std::filesystem::path& dir);

  std::size_t size() const;
  const BlockSetConfig& config() const;
  const BlockRecord& record(std::size_t i) const;
  const std::vector<BlockRecord>& records() const;
  // Indices of the blocks of one split, ascending.
  std::vector<std::size_t> indicesOfSplit(const std::string& split) const;
  LocalBlock read(std::size_t i) const;
  // The rooms' class vocabulary (index.json "class_names"; empty in caches written
  // before it was recorded) and the room folder the cache was made from ("rooms").
  const std::vector<std::string>& classNames() const;
  const std::filesystem::path& roomsDir() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace voxscene
