// A shape in the canonical unit space of retrieval (Method, "Anisotropy Asset
// Retrieval"): its box scaled per axis onto the unit cube and sampled at K^3 cells
// (K = K_A). Assets and queries become UnitShapes so that the Soft Chamfer Score
// compares shapes independent of size and proportions.
//
// Cell (x, y, z) covers [x, x+1) / K of the unit cube; its linear index is
// (z K + y) K + x. Distances are in cell units; squared distances between cell
// centres are integers, so both nearest-point paths (kd-tree, distance transform) give
// exactly the same numbers.
#pragma once

#include <cstdint>
#include <vector>

namespace voxscene {

struct UnitShape {
  int resolution = 0;                // K
  std::vector<std::uint32_t> points; // occupied cells, linear indices, ascending
  // Per cell (K^3, x fastest): squared Euclidean distance to the nearest occupied
  // cell centre, cell units (0 on occupied cells; kNoSite everywhere when empty).
  std::vector<std::uint16_t> sq_dist;
  // Occupancy as a bit set (bit i of word i / 64 = cell i), K^3 bits rounded up to
  // whole words: exact overlaps are counted by popcount, so only the cells outside the
  // other shape need a distance lookup.
  std::vector<std::uint64_t> bits;
  // Distance shells for upper bounds of the score: shells[s] (bits.size() words each,
  // concatenated) holds the cells with sq_dist <= kShellSq[s].
  static constexpr int kShells = 5;
  static constexpr std::uint16_t kShellSq[kShells] = {1, 2, 4, 8, 16};
  std::vector<std::uint64_t> shells;

  static constexpr std::uint16_t kNoSite = 0xFFFF;

  bool empty() const { return points.empty(); }
  bool occupied(std::uint32_t cell) const { return sq_dist[cell] == 0; }

  // From a K^3 occupancy array (x fastest, non-zero = occupied). K in [1, 147] so that
  // 3 (K-1)^2 fits the uint16 distances. Computes the exact distance transform.
  static UnitShape fromOccupancy(const std::vector<std::uint8_t>& occ, int resolution);
  // From `sq_dist` alone (as stored in the asset index): rebuilds `points`.
  static UnitShape fromSquaredDistances(std::vector<std::uint16_t> sq_dist, int resolution);
};

// Occupancy IoU of two shapes of one resolution (1 for two empty shapes).
double occupancyIoU(const UnitShape& a, const UnitShape& b);

}  // namespace voxscene
