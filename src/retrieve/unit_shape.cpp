#include "voxscene/retrieve/unit_shape.h"

// Hardware popcount (every x86-64 CPU since 2008; the default target lacks it and
// __builtin_popcountll becomes a library call, 5x slower here).
#if defined(__x86_64__)
#pragma GCC target("popcnt")
#endif

#include <algorithm>
#include <limits>

#include "voxscene/error.h"
#include "voxscene/voxel/distance_transform.h"

namespace voxscene {

namespace {
void fillBits(UnitShape& s) {
  const std::size_t words = (s.sq_dist.size() + 63) / 64;
  s.bits.assign(words, 0);
  for (std::uint32_t p : s.points) s.bits[p >> 6] |= std::uint64_t(1) << (p & 63);
  s.shells.assign(words * UnitShape::kShells, 0);
  for (std::size_t i = 0; i < s.sq_dist.size(); ++i)
    for (int k = 0; k < UnitShape::kShells; ++k)
      if (s.sq_dist[i] <= UnitShape::kShellSq[k]) s.shells[k * words + (i >> 6)] |= std::uint64_t(1) << (i & 63);
}
}  // namespace

UnitShape UnitShape::fromOccupancy(const std::vector<std::uint8_t>& occ, int k) {
  VOX_CHECK(k >= 1 && k <= 147);
  VOX_CHECK_EQ(occ.size(), static_cast<std::size_t>(k) * k * k);
  const std::vector<std::uint32_t> d = squaredDistanceTransform(occ, k, k, k);
  UnitShape s;
  s.resolution = k;
  s.sq_dist.resize(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    s.sq_dist[i] = d[i] == kNoSiteDistance ? kNoSite : static_cast<std::uint16_t>(d[i]);
    if (d[i] == 0) s.points.push_back(static_cast<std::uint32_t>(i));
  }
  fillBits(s);
  return s;
}

UnitShape UnitShape::fromSquaredDistances(std::vector<std::uint16_t> sq, int k) {
  VOX_CHECK_EQ(sq.size(), static_cast<std::size_t>(k) * k * k);
  UnitShape s;
  s.resolution = k;
  s.sq_dist = std::move(sq);
  for (std::size_t i = 0; i < s.sq_dist.size(); ++i)
    if (s.sq_dist[i] == 0) s.points.push_back(static_cast<std::uint32_t>(i));
  fillBits(s);
  return s;
}

double occupancyIoU(const UnitShape& a, const UnitShape& b) {
  VOX_CHECK_EQ(a.resolution, b.resolution);
  if (a.empty() && b.empty()) return 1.0;
  std::size_t inter = 0;
  for (std::size_t w = 0; w < a.bits.size(); ++w) inter += __builtin_popcountll(a.bits[w] & b.bits[w]);
  const std::size_t uni = a.points.size() + b.points.size() - inter;
  return static_cast<double>(inter) / static_cast<double>(uni);
}

}  // namespace voxscene
