// The anchor conditions of one local block (Method, "Anchor Conditions"; Training
// Policy), rasterised on the block's K^3 lattice in a compact form the LDM expands
// into channels:
//   c_gen  N_c + 1 channels: one-hot class of every generated-object voxel, plus a
//          structure channel (walls, floor, ceiling, voxels beyond the room, and
//          objects of a class outside the vocabulary);
//   c_p    N_c channels: the pending anchors as oriented boxes, multi-hot where boxes
//          of different classes overlap (logical OR);
//   c_t    2 channels: the target anchor's box and the anchor kernel; plus the
//          category y_i, broadcast by the model.
// Expansion (Training Policy): every box's extents grow by 2E (E = block.shift_extent
// voxels along the box's own axes), so a box shifted by any δ ∈ [-E, E] still encloses
// the object. The kernel is the set of voxels whose centre lies within E + ½ voxel
// per axis of the anchor centre: s_k = 2E + 1 voxels when the centre is a voxel
// centre, and it always contains the voxel holding the unshifted centre.
//
// The block lattice (blocks/local_block.h): voxel (a, b, c) has its centre at
// ((a, b, c) - K/2 + 0.5 + shift) * s in the frame of `frame` (a box used only for its
// position and yaw).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/box.h"

namespace voxscene {

struct BlockLattice {
  Box frame;               // position and yaw of the block centre (size unused)
  glm::ivec3 shift{0};     // δ_l, voxels
  int size = 32;           // K
  float voxel_size = 0.f;  // s, metres

  // Continuous voxel coordinates (voxel centres at integers) of a room-frame point.
  glm::vec3 voxelCoords(const glm::vec3& world) const;
  glm::vec3 voxelCentre(int a, int b, int c) const;  // room frame
};

// An anchor: an ATISS box and its class (index into the object classes, -1 unknown).
struct ClassBox {
  Box box;
  int cls = -1;
};

struct BlockConditions {
  int size = 0;                        // K
  int num_classes = 0;                 // N_c (object classes; structure excluded)
  // K^3: c_gen as a class per voxel: -1 none, 0..N_c-1 a generated object's class,
  // N_c structure.
  std::vector<std::int16_t> gen;
  // K^3: c_p as a bit mask over the object classes (bit c: inside a pending box of
  // class c). N_c <= 64.
  std::vector<std::uint64_t> pending;
  // K^3: c_t, bit 0 inside the target box, bit 1 inside the anchor kernel.
  std::vector<std::uint8_t> target;
  int target_class = -1;               // y_i (-1: no category vector)

  // Voxels set in one channel (tests, logs).
  std::size_t genCount(int cls) const;      // cls in [0, N_c]; N_c = structure
  std::size_t pendingCount(int cls) const;
  std::size_t targetBoxCount() const;
  std::size_t kernelCount() const;
};

struct ConditionInputs {
  BlockLattice lattice;
  int num_classes = 0;        // N_c; class indices >= N_c in `cls` read as structure
  glm::ivec3 expand{0};       // E, voxels
  // The block's G_o content (LocalBlock::cls / instance, K^3). A voxel counts in c_gen
  // when its instance is structure (-1) or `generated(instance)` holds; others are
  // ignored (the target itself, pending objects, free space).
  const std::vector<std::int16_t>* cls = nullptr;
  const std::vector<std::int32_t>* instance = nullptr;
  std::function<bool(std::int32_t)> generated;
  std::vector<ClassBox> pending;  // room frame, unexpanded
  ClassBox target;                // the target anchor, room frame, unexpanded
};

// Throws FormatError for N_c outside [1, 64] or arrays of the wrong size.
BlockConditions rasteriseConditions(const ConditionInputs& in);

}  // namespace voxscene
