// A bounded final settle (issue 14, beyond the paper): a last pass over the placed CAD
// solids that removes residual object–object, object–structure and object–wall
// penetrations by small moves and shrinks, each bounded, so that the planner's intent
// (where each object is) survives.
//
// The solids are those of the evaluation (surface band + hole filling at `pitch`, the
// paper's s_e). Per object, a move is a translation t in x/z on the lattice (|t| ≤
// max_move; objects never move in y, so what rests stays resting and what hangs stays
// hanging) and a shrink f per canonical axis in [1 − max_shrink, 1] (x and z about the
// box centre, y about the box bottom). The cost of a move is the number of the object's
// solid voxels that land in another object's solid (core in core with contact_ok), in
// the structure's solid, or with their centre outside the floor polygon dilated by
// `floor_margin`; the smallest move (translation, then shrink) among those of least
// cost wins. Objects are visited in
// order of decreasing cost, in `rounds` rounds, each object's move always measured
// from its original placement: no object ever ends further than max_move from where it
// was, or smaller than 1 − max_shrink. Deterministic.
#pragma once

#include <vector>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/geometry/polygon.h"

namespace voxscene {

struct SettleOptions {
  float pitch = 0.02f;         // metres: the evaluation's s_e
  float max_move = 0.075f;     // metres (default: one layout voxel of the room models)
  float max_shrink = 0.05f;    // share of each extent
  float floor_margin = 0.01f;  // metres: η of the wall test (the evaluation's is 0.02)
  int rounds = 3;
  // Contact is not a collision: objects collide where the cores of their solids (the
  // voxels whose six neighbours are solid too) meet; two surface layers sharing voxels
  // is furniture standing flush, as in real rooms, and is left alone.
  bool contact_ok = true;
};

struct SettleObject {
  Mesh mesh;  // placed, room frame
  Box box;    // the box the mesh stands for (its centre and axes; room frame)
};

struct SettleMove {
  glm::vec3 translation{0.f};                   // room frame, metres (y = 0)
  glm::vec3 scale{1.f};                         // per canonical axis of the box
  std::size_t cost_before = 0, cost_after = 0;  // conflicting solid voxels
  // The settled placement: applied after the object's placement matrix.
  glm::mat4 matrix(const Box& box) const;
};

// `floor`: room frame (x, z), empty for none (shelves); `structure`: fixed meshes in the
// room frame (a shelf's body), may be empty.
std::vector<SettleMove> settleObjects(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                      const std::vector<Mesh>& structure, const SettleOptions& opt = {});

}  // namespace voxscene
