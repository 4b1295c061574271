// How far to trust a planner's anchors over the model's voxels (beyond the
// paper): a scene whose anchors, furnished with their retrieved models, collide with
// each other is the mark of a noisy planner.
//
// In a real room the furniture does not share space: a chair tucked under a table
// stands between its legs, under its top, and a nightstand flush with a bed touches
// it. (Box against box cannot tell: a tucked chair's footprint is half inside the
// table's, its height range inside the table's too.) A planner that crowds objects or
// scatters them puts models inside each other: a fifth or more of each one's solid.
// Where they collide so, the whole scene's positions err, the free ones' too: a
// crowding planner pulls every object towards another, and the ones it pulled into
// space collide with nothing. Two estimates are better than those anchors there: the
// nearest arrangement of the boxes in which they do not overlap and stay inside the
// floor (the box solver, layout/box_solver.h: it undoes what pulled them together),
// and the model's own voxels (it was trained to move anchors back into a plausible
// room). Each object of such a scene starts from its anchor moved towards its solved
// box, by at most `max_solver_move` (in a dense room the solver's pushes cascade, and
// an object far from any collision can be pushed half a metre), then `voxel_weight` of
// the way to its voxels' centre. In a consistent scene it starts from its anchor,
// which is better than either there (the voxels sit a lattice voxel or so off even
// from perfect anchors, and the solver pushes apart what a room keeps together).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/retrieve/settle.h"

namespace voxscene {

// Where retrieve starts each object from: auto (its anchor, unless the scene's anchors
// crowd each other), always the anchors, always their separation.
enum class AnchorStartMode { kAuto, kAnchors, kSolved };
// "auto" | "anchors" | "solved"; throws ConfigError naming the value otherwise.
AnchorStartMode anchorStartModeFromString(const std::string& s);

struct AnchorTrustOptions {
  double untrusted = 0.05;    // crowding above which a scene's anchors are not kept as given
  float voxel_weight = 0.5f;  // in [0, 1]: then, the voxels' share of each start
  // Metres: the most the solver's separation moves a start (retrieve: twice the anchor
  // reach, E layout voxels, the shifts the model was trained to correct).
  float max_solver_move = 0.3f;
};

// The scene's crowding: the mean over the objects of the share of each one's solid
// (its model placed in its anchor's box, voxelised at the settle's pitch) that lies in
// another object's solid; in [0, 1]. `at_anchors`: as for settleObjects (room frame);
// walls and structure do not count.
double anchorCrowding(const std::vector<SettleObject>& at_anchors, float pitch);

// Where retrieve starts each object of a scene from (x/z; y, size and yaw stay the
// anchor's), and why.
struct AnchorStarts {
  double crowding = 0;       // anchorCrowding of the anchors
  bool solved = false;       // the anchors were separated first (crowding > untrusted)
  float voxel_weight = 0.f;  // the voxels' share of each start
  std::vector<Box> boxes;    // one an anchor
};

// `anchors` and `voxel_centres` (room frame; one an anchor) of one scene whose objects
// stay inside `floor` (room frame x/z: a room's floor, a shelf's body; may be empty: no
// bounds for the solver), whose anchors crowd each other by `crowding`.
AnchorStarts anchorStarts(const std::vector<Box>& anchors, const std::vector<glm::vec3>& voxel_centres,
                          const Polygon2& floor, double crowding, const AnchorTrustOptions& opt = {});

}  // namespace voxscene
