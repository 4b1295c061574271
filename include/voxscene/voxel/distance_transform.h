// Exact squared Euclidean distance transforms of occupancy arrays: the blocks' signed
// distance targets, the retrieval shapes' Soft Chamfer distances and the fit's
// distance-to-voxels all read them.
#pragma once

#include <cstdint>
#include <vector>

namespace voxscene {

// The distance of every cell when the array has no non-zero cell.
inline constexpr std::uint32_t kNoSiteDistance = UINT32_MAX;

// Felzenszwalb & Huttenlocher 2012, three separable 1-D passes, of an nx * ny * nz
// occupancy array (x fastest): per cell the squared distance, in cells, to the nearest
// non-zero cell; kNoSiteDistance when there is none.
std::vector<std::uint32_t> squaredDistanceTransform(const std::vector<std::uint8_t>& occ, int nx, int ny, int nz);

}  // namespace voxscene
