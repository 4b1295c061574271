#include "voxscene/retrieve/collision_aware.h"

#include <algorithm>
#include <map>
#include <memory>
#include <numeric>

#include "voxscene/voxel/solid_voxels.h"
#include "voxscene/io/obj_io.h"

namespace voxscene {

CollisionAwareStats chooseCollisionAware(const AssetIndex& index, const std::vector<RetrievalObject>& objects,
                                         std::vector<Placement>& placements, float pitch) {
  const Lattice lattice{pitch, glm::vec3(0.f)};
  std::map<int, std::shared_ptr<const Mesh>> meshes;
  auto solidOf = [&](int asset, const Box& box) {
    auto it = meshes.find(asset);
    if (it == meshes.end())
      it = meshes.emplace(asset, std::make_shared<const Mesh>(readObj(index.assets()[asset].obj_path))).first;
    Mesh m = *it->second;
    m.transform(placementMatrix(index.assets()[asset], box));
    return solidVoxels(m, lattice);  // the evaluation's solids
  };

  std::vector<std::size_t> order(objects.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return objects[a].box.volume() > objects[b].box.volume(); });

  CollisionAwareStats st;
  std::vector<OccupancyGrid> placed;
  for (std::size_t i : order) {
    Placement& p = placements[i];
    if (p.asset < 0) continue;
    std::vector<int> choices = {p.asset};
    for (const auto& c : p.top)
      if (std::find(choices.begin(), choices.end(), c.asset) == choices.end()) choices.push_back(c.asset);
    std::size_t best_shared = 0;
    int best = -1;
    OccupancyGrid best_solid;
    for (int a : choices) {
      OccupancyGrid solid = solidOf(a, objects[i].box);
      std::size_t shared = 0;
      for (const auto& q : placed) shared += intersectionCount(solid, q);
      if (a == p.asset) st.shared_before += shared;
      if (best < 0 || shared < best_shared) {
        best = a;
        best_shared = shared;
        best_solid = std::move(solid);
      }
      if (best_shared == 0) break;  // nothing can beat no contact
    }
    st.shared_after += best_shared;
    if (best != p.asset) ++st.changed;
    p.asset = best;
    placed.push_back(std::move(best_solid));
  }
  return st;
}

}  // namespace voxscene
