// The object-centric local block G_l^i of one object (Method, "Object-centric
// Generation"; Appendix A.1): a K^3 grid of the global grid's voxel size, centred at
// the object's box position and canonicalised by the inverse of its yaw, filled by
// nearest-neighbour sampling of G_o.
//
// Geometry. Block voxel (a, b, c) (x fastest: linear index (c K + b) K + a) has its
// centre, in the object's canonical frame (metres),
//     p_local = ((a, b, c) - K/2 + 0.5 + shift) * s
// and samples G_o at lattice.indexOf(box.toWorld(p_local)) (the G_o voxel containing
// that point). So with K even the box centre lies on the corner shared by the 8 middle
// voxels, and an object whose box is symmetric about its centre fills the block
// symmetrically. A G_o index outside the grid reads as structure (rooms end at walls,
// floor and ceiling), with the grid's "structure" class if it has one.
//
// Channels per voxel:
//  - state τ: 0 free (instance 0), 1 context (structure or any other object),
//    2 target (instance object_index + 1);
//  - class: the semantic class of G_o (index into grid.class_names), -1 on free voxels;
//    structure keeps its class, so the LDM's conditions see walls as walls;
//  - instance: the G_o instance id (0 free, -1 structure, j+1 object j), so the LDM's
//    context masking can split context objects into generated and pending ones;
//  - sdf: the truncated signed distance of the isolated target (τ = 2 alone), voxel
//    units, see targetSdf().
//
// Shifts. The cached training blocks are canonical (shift 0). The spatial
// augmentation δ_l ∈ [-E, E] (config `block.shift_extent`) is applied at training time
// by re-extracting with `shift` (this API) or by shifting the cached arrays with a
// margin the trainer chooses; the cache itself does not hold a margin.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/box.h"
#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

struct LocalBlockOptions {
  int size = 32;             // K, voxels per axis, in [2, 256]
  glm::ivec3 shift{0};       // δ_l: the block centre moves by shift * s in the canonical frame
  int sdf_truncation = 4;    // T, voxels, in [1, 11] (see targetSdf)
};

enum BlockState : std::uint8_t { kBlockFree = 0, kBlockContext = 1, kBlockTarget = 2 };

struct LocalBlock {
  int size = 0;                        // K
  std::int32_t target_instance = 0;    // object_index + 1
  std::vector<std::uint8_t> state;     // K^3, BlockState
  std::vector<std::int16_t> cls;       // K^3, -1 on free voxels
  std::vector<std::int32_t> instance;  // K^3, G_o instance ids
  // K^3: signed squared distance of targetSdf() before the square root, clamped to
  // ±T^2 (integers: exact, and what the shard stores as int8).
  std::vector<std::int8_t> sdf_sq;

  std::size_t voxels() const { return state.size(); }
  std::size_t offset(int a, int b, int c) const {
    return (static_cast<std::size_t>(c) * size + b) * size + a;
  }
  std::size_t count(BlockState s) const;
  // The truncated SDF in voxel units: sign(sdf_sq) * sqrt(|sdf_sq|), so in [-T, T].
  float sdf(std::size_t i) const;
  std::vector<float> sdfValues() const;
};

// Extracts the block of object `object_index` (instance object_index + 1) whose ATISS
// box (room frame) is `box`. Throws ConfigError for K or T out of range and
// FormatError if the object index is negative.
LocalBlock extractLocalBlock(const InstanceGrid& grid, const Box& box, int object_index,
                             const LocalBlockOptions& opt = {});

// Signed squared distance of the isolated target of a K^3 state array, clamped to
// ±T^2. Convention (voxel units, distances between voxel centres, so every |value| is
// the square root of an integer and the surface lies between the -1 and +1 voxels):
//  - outside voxel (τ != 2): + squared distance from its centre to the nearest target
//    voxel centre (1 next to a face); T^2 where the block has no target;
//  - inside voxel (τ = 2): - squared distance to the nearest non-target voxel centre
//    in the block (-1 on the target's boundary layer). Voxels beyond the block are not
//    seen: a target cut by the block edge has no surface there; a block that is all
//    target reads -T^2.
// Exact: squaredDistanceTransform (voxel/distance_transform.h) on both masks.
std::vector<std::int8_t> targetSignedSquaredDistance(const std::vector<std::uint8_t>& state, int size,
                                                      int truncation);

}  // namespace voxscene
