// Beyond the paper: collision-aware choice among the top-k retrieved models.
// Objects are visited in order of decreasing box volume (the order the voxelizer gives
// contested voxels); each takes, among its chosen model and its top-k candidates, the
// one whose placed mesh shares the fewest solid voxels (surface band + hole filling at
// `pitch`) with the meshes already placed; ties keep the earlier (better-ranked)
// choice. `placements[i].asset` is updated; matrices and scores are the caller's.
#pragma once

#include <vector>

#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/retriever.h"

namespace voxscene {

struct CollisionAwareStats {
  int changed = 0;               // objects whose model changed
  std::size_t shared_before = 0;  // solid voxels shared with earlier objects, as retrieved
  std::size_t shared_after = 0;   // ... after the choice
};

// Throws IoError naming the file when an asset's raw_model.obj cannot be read.
CollisionAwareStats chooseCollisionAware(const AssetIndex& index, const std::vector<RetrievalObject>& objects,
                                         std::vector<Placement>& placements, float pitch);

}  // namespace voxscene
