// The search behind settleObjects (retrieve/settle.h), in its passes. Internal to the
// retrieve module: the lattice, the occupancy every object's solid leaves on it, each
// object's candidate moves, and the rounds that pick among them.
//
// Order of the passes (SettleSearch's constructor runs the first five, run() the rest):
//   1. voxelizeObjects   each object's solid voxels at the pitch (the evaluation's solids);
//   2. buildOccupancy    how many objects cover each voxel, the structure's solid, and the
//                        lattice columns outside the floor;
//   3. prepareMoves      where each voxel lands under a shrink or turn (Mapper), and each
//                        object's candidate moves, smallest first;
//   4. findSupports      (stay_supported) the objects that stand on the structure;
//   5. findRiskyVoxels   the voxels some move could bring into a collision (the others
//                        cost nothing under any move, and are never counted again);
//   6. jumpRounds        (jumps) a round moves one object the whole way to its nearest
//                        place of fewer collisions (free_only: of none);
//   7. stepRounds        (else) every colliding object moves one lattice step a round
//                        (gradual_shrink: one shrink level), both of two that meet giving way.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "voxscene/geometry/aabb.h"
#include "voxscene/retrieve/settle.h"
#include "voxscene/voxel/dense_grid.h"

namespace voxscene {

// 1 for each (x, z) lattice column from `lo` (dims.x × dims.y of them, x fastest) whose
// centre lies outside `floor` dilated by `margin`; empty for no floor.
std::vector<std::uint8_t> outsideColumns(const Polygon2& floor, const glm::ivec2& lo, const glm::ivec2& dims,
                                         float pitch, float margin);

struct SolidVoxel {
  glm::ivec3 v;
  glm::vec3 local{0.f};  // its centre in the box's frame about the pivot (Mapper::local)
  bool core = true;      // meets other objects (with contact_ok: only where all six neighbours are solid)
  bool inner = true;     // meets the structure (with structure_contact_ok: likewise)
  bool interior = false;  // all six neighbours solid, whatever the options
};

// fixed_'s values: the structure's shell, and the shell's interior (six neighbours in it).
constexpr std::uint8_t kStructureShell = 1, kStructureInterior = 2;

struct Move {
  glm::ivec2 step{0};  // translation in lattice steps (x, z)
  glm::vec3 scale{1.f};
  glm::ivec3 level{0};  // the shrink's level per axis (0: none)
  float yaw = 0;        // turn, radians
  glm::mat3 turn{1.f};  // yawMatrix(yaw)
  float size = 0;       // how big the move is: smaller moves win ties
  bool still() const { return scale == glm::vec3(1.f) && yaw == 0.f; }
};

// Where the solid voxel `p` of an object lands under a move, as a lattice index.
struct Mapper {
  float pitch;
  glm::mat3 r, rt;
  glm::vec3 pivot;  // room frame
  // The centre of voxel `v` in the box's frame about the pivot: worked out once a voxel,
  // as every shrink and turn of the search maps it again.
  glm::vec3 local(const glm::ivec3& v) const { return rt * ((glm::vec3(v) + 0.5f) * pitch - pivot); }
  glm::ivec3 operator()(const SolidVoxel& p, const Move& m) const {
    if (m.still()) return p.v + glm::ivec3(m.step.x, 0, m.step.y);
    glm::vec3 a = r * (p.local * m.scale);
    if (m.yaw != 0.f) a = m.turn * a;  // yawMatrix(0) is the identity: the same, exactly
    const glm::vec3 q = pivot + a + glm::vec3(m.step.x * pitch, 0.f, m.step.y * pitch);
    return glm::ivec3(glm::floor(q / pitch));
  }
};

class SettleSearch {
 public:
  // Passes 1 to 5. `objects`, `floor` and `opt` must outlive the search.
  SettleSearch(const std::vector<SettleObject>& objects, const Polygon2& floor, const std::vector<Mesh>& structure,
               const SettleOptions& opt);
  // Passes 6 or 7, then each object's move and its costs before and after.
  std::vector<SettleMove> run();

 private:
  // 1. points_ (and their core/inner flags), all_: the lattice box of every solid.
  void voxelizeObjects();
  // 2. count_ (objects' cores per voxel, each placed as it stands), fixed_ (the
  // structure's shell and its interior), outside_ (columns outside the floor), over all_ grown by the reach.
  void buildOccupancy(const std::vector<Mesh>& structure);
  // 3. mappers_ and moves_: the translations within each object's bound times the
  // shrinks within its bound, times the turns that square it with a wall; sorted by
  // sizeOf, smallest first.
  void prepareMoves();
  // 4. stands_at_: the bottom of each object that stands on the structure (within a pitch).
  void findSupports(const std::vector<Mesh>& structure);
  // 5. risky_: per object, its voxels near another's solid, the structure or a wall, by
  // as much as any two moves could bring them together.
  void findRiskyVoxels();
  // 6. With jumps: a round moves the one colliding object whose nearest place of fewer
  // collisions is nearest (one that frees it first; of equal ones the smaller object).
  void jumpRounds();
  // 7. Else: in order of decreasing cost each object takes its best move within one
  // lattice step of where it is (gradual_shrink: one shrink level per axis towards its aim).
  void stepRounds();
  // The best move of object i for this round of stepRounds, given its cost now.
  Move nextStep(std::size_t i, std::size_t cost_now);  // not const: supportedAfter caches
  Move nextShrink(std::size_t i, std::size_t cost_now) const;

  // The cost of one voxel `p` landing at `c` (the object itself not in count_).
  std::size_t voxelCost(const glm::ivec3& c, const SolidVoxel& p) const;
  // Object i's cost under move m over `pts`, counting up to `stop_at` at most.
  std::size_t costOf(std::size_t i, const std::vector<SolidVoxel>& pts, const Move& m, std::size_t stop_at) const;
  // Its cost as it stands (taken out of count_ and put back).
  std::size_t fullCost(std::size_t i);
  // Adds (+1) or removes (-1) object i's cores, as it stands, to count_.
  void place(std::size_t i, int delta);
  // Its distance from where it would rather be, plus its shrink and turn, each in units
  // of its bound.
  float sizeOf(std::size_t i, const Move& m) const;
  // With stay_supported: whether an object that stands on the structure still does
  // after move m (cached per translation).
  bool supportedAfter(std::size_t i, const Move& m);
  // With free_only: its risky voxels in the structure under m; whether under m it meets
  // no other object and nothing outside the floor, the structure in at most `tolerated`
  // voxels, and the structure's interior with none of its own.
  std::size_t structureCost(std::size_t i, const Move& m) const;
  bool freeAt(std::size_t i, const Move& m, std::size_t tolerated) const;
  float swingOf(std::size_t i) const;

  const std::vector<SettleObject>& objects_;
  const Polygon2& floor_;
  const SettleOptions& opt_;
  const float pitch_;
  const float max_turn_;  // radians
  const std::size_t n_;
  std::vector<Move> current_;
  std::vector<std::vector<SolidVoxel>> points_, risky_;
  Aabb all_;  // lattice indices, as floats
  glm::ivec3 lo_{0};
  int nx_ = 0;
  DenseGrid<std::uint16_t> count_;
  DenseGrid<std::uint8_t> fixed_;
  std::vector<std::uint8_t> outside_;
  std::vector<Mapper> mappers_;
  std::vector<std::vector<Move>> moves_;
  std::vector<const Mesh*> supports_;
  std::vector<std::optional<float>> stands_at_;
  std::vector<std::map<std::pair<int, int>, bool>> supported_steps_;
};

}  // namespace voxscene
