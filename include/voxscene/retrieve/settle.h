// A bounded final settle (beyond the paper): a last pass over the placed CAD
// solids that removes residual object–object, object–structure and object–wall
// penetrations by small moves and shrinks, each bounded, so that the planner's intent
// (where each object is) survives.
//
// The solids are those of the evaluation (surface band + hole filling at `pitch`, the
// paper's s_e). Per object, a move is a translation t in x/z on the lattice (|t| ≤
// max_move; objects never move in y, so what rests stays resting and what hangs stays
// hanging) and a shrink f per canonical axis in [1 − max_shrink, 1] (x and z about the
// box centre, y about the box bottom). The cost of a move is the number of the object's
// solid voxels that land in another object's solid (the evaluation's own test: shared
// voxels; only core in core with contact_ok), in the structure's solid, or with their
// centre outside the floor polygon dilated by `floor_margin`. Among the moves of least
// cost the smallest wins, a move's size being its distance from where the object would
// rather be (`preferred`: the anchor, for a model the fit moved off it) plus its shrink.
// Objects are visited in order of decreasing cost, in `rounds` rounds, and move at most
// one lattice step a round: two objects that meet both give way, half each, as a
// planner's error is as likely in either (it is what brought them together). Every move
// is measured from the object's original placement: no object ever ends further than
// max_move from where it was, or smaller than 1 − max_shrink. Deterministic.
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
  bool shrink_height = true;   // false: x and z only
  // A turn that squares the object with a wall (its axes parallel to an edge of the
  // floor), when within this many degrees: a planner's yaw a few degrees off swings a
  // long object's corner into the wall it stands against. 0: no turns.
  float max_turn_deg = 10.f;
  float floor_margin = 0.01f;  // metres: η of the wall test (the evaluation's is 0.02)
  int rounds = 12;             // enough for max_move / pitch steps each way, and back
  // With contact_ok, contact is not a collision: objects collide only where the cores of
  // their solids (the voxels whose six neighbours are solid too) meet, and two surface
  // layers sharing voxels (furniture standing flush) is left alone. Off by default: the
  // evaluation counts every shared voxel, and a pitch of air between two pieces of
  // furniture that touch is invisible.
  bool contact_ok = false;
  // With structure_contact_ok, an object meets the structure only where the core of its
  // solid does: an item's bottom layer sharing voxels with the board it stands on is
  // where it rests, not a collision that x/z moves could (or should) remove.
  bool structure_contact_ok = false;
  // With stay_supported, an object that stands on the structure (its bottom within a
  // pitch of the structure's highest point under its centre: a shelf item on its board)
  // takes no translation after which it would not stand on it firmly (the board under
  // its centre and a margin of a pitch, at most half its half-width, each way): an item
  // is not moved off its board, nor to its edge, where it would tip over.
  bool stay_supported = false;
  // The shrinks tried per axis: `shrink_levels` below 1, evenly spaced down to
  // 1 − max_shrink (2: 1 − max_shrink/2 and 1 − max_shrink).
  int shrink_levels = 2;
  // With gradual_shrink, an object's shrink changes by at most one level per axis a
  // round, as its translation moves one lattice step: two objects that meet both give
  // way, instead of the first visited taking the whole shrink.
  bool gradual_shrink = false;
  // With gradual_shrink, the shrink aimed at minimises the collisions plus shrink_cost
  // per solid voxel it gives up (0: the fewest collisions, whatever the shrink).
  float shrink_cost = 0.f;
  // With jumps, an object may go anywhere within its bound in one round (the nearest
  // place of least cost), not one lattice step a round: what collides on a plateau (a
  // chair's back under a table's top) is freed only by a move the whole way out.
  bool jumps = false;
  // With jumps and free_only, an object moves only to a place where it is free: its
  // solid meets no other object's and nothing outside the floor, and the structure no
  // more than where it stands (a shelf item meets the board it stands on wherever it
  // stands on it) and never with its interior in the interior of the structure's shell
  // (sunk into a panel: then it is not free where it stands either). A move beyond the
  // bounded passes' reach is worth it only where it ends the collision.
  bool free_only = false;
};

struct SettleObject {
  Mesh mesh;  // placed, room frame
  Box box;    // the box the mesh stands for (its centre and axes; room frame)
  // Where the object would rather be, relative to its placement (room frame x/z, metres):
  // equal costs go to the move nearest it. 0: where it is.
  glm::vec2 preferred{0.f};
  // This object's own bound on its translation (at most SettleOptions::max_move; 0:
  // it stays put); < 0: max_move.
  float max_move = -1.f;
  // Likewise its own bound on the shrink (share of an extent, at most
  // SettleOptions::max_shrink); < 0: max_shrink.
  float max_shrink = -1.f;
};

struct SettleMove {
  glm::vec3 translation{0.f};                   // room frame, metres (y = 0)
  glm::vec3 scale{1.f};                         // per canonical axis of the box
  float yaw = 0;                                // turn about the vertical, radians (yawMatrix)
  std::size_t cost_before = 0, cost_after = 0;  // conflicting solid voxels
  std::size_t voxels = 0;                       // the object's solid voxels
  // The settled placement: applied after the object's placement matrix.
  glm::mat4 matrix(const Box& box) const;
  // The box `box` becomes under matrix(box): moved, turned, shrunk about its bottom centre.
  Box applied(const Box& box) const;
};

// The options of retrieve's anchor shift (result_retrieval.cpp), the settle's pass that
// finds, for each model kept at its anchor, the nearest place within `reach` where it is
// free: the settle's pitch and costs, translations up to `reach`, and the settle's
// shrinks in x and z (its moves are in x/z; a shrink in height would cost thrice the
// time for what collides in y, which the final settle sees to). A place counts as free where the model fits shrunk by as much as the final
// settle may shrink it: a planner's size errs as its position does, and two boxes of
// flush furniture that are a few per cent too big overlap by as much, which moving
// them apart would turn into a centre error. The caller applies the move and the
// shrink, and gives the final settle what is left of the shrink bound
// (remainingShrink): no object is shrunk by more than the settle's bound in all.
SettleOptions anchorShiftOptions(const SettleOptions& settle, float reach);
// The options of retrieve's last resort (result_retrieval.cpp): a model kept at its
// planner's size that still collides after the final settle is shrunk in x and z where
// it stands, by at most `max_shrink`, in steps no coarser than the settle's bound, both
// of two colliding models giving way (gradual_shrink), and only as far as the collisions
// it removes are worth the solid it gives up (shrink_cost).
SettleOptions lastResortOptions(const SettleOptions& settle, float max_shrink);
// The options of retrieve's last resort's move (result_retrieval.cpp): a model that still
// collides after the shrinks moves, in x/z, to the place of fewest collisions within
// `reach` (those set to move: the caller's SettleObject::max_move), nearest where it
// would rather be (its `preferred`: the anchor); one model a round (jumps), up to
// two rounds an object of `objects`.
SettleOptions lastResortMoveOptions(const SettleOptions& settle, float reach, std::size_t objects);
// The options of retrieve's separation (scene_placement.h): a model still colliding
// after the last resort moves in x/z to the free place nearest where it would rather be,
// within `reach` (the caller's SettleObject::max_move: separationReach), one model a
// round (jumps, free_only).
SettleOptions separationOptions(const SettleOptions& settle, float reach, std::size_t objects);
// The shrink bound left after a shrink to `scale` (per canonical axis), out of
// `max_shrink`: what keeps the smallest axis within 1 − max_shrink of its extent.
float remainingShrink(const glm::vec3& scale, float max_shrink);

// How deep each object's solid (the evaluation's, at `pitch`) is in collision, metres
// (0, 0 where it collides with nothing). What it collides with: each other object it
// shares voxels with, outside `floor` dilated by `floor_margin` (empty: no floor), and
// `structure` where the solid's interior meets the interior of the structure's shell
// (an item sunk into a panel; standing on a board or touching one is contact).
struct CollisionDepth {
  // Of what it collides with, the deepest: per partner, the shortest translation along
  // a lattice axis (±x or ±z) that frees the solid from it.
  float deepest = 0.f;
  // The shortest translation along a lattice axis that frees it from all of them at
  // once (a corner table deep in a sofa and in the coffee table beside it), at most the
  // two widest solids' extents (or, outside the floor, twice its widest solid's).
  float clear = 0.f;
};
std::vector<CollisionDepth> collisionDepths(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                            const std::vector<Mesh>& structure, float pitch, float floor_margin);

// How far the separation may move a model that still collides: twice the shortest way
// out of everything it collides with (`depth.clear`; that way often ends in a wall or a
// third model, and the nearest free place lies beside it), but no more than four times
// its depth in its deepest partner (a desk that shares a voxel with a wall and a chair
// does not cross the room), and a pitch.
float separationReach(const CollisionDepth& depth, float pitch);

// `floor`: room frame (x, z), empty for none (shelves); `structure`: fixed meshes in the
// room frame (a shelf's body), may be empty.
std::vector<SettleMove> settleObjects(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                      const std::vector<Mesh>& structure, const SettleOptions& opt = {});

}  // namespace voxscene
