// A non-learned rival to generation (`voxscene solve-boxes`): moves a planner's anchor
// boxes apart and back inside the room, nothing else. Its output goes through the same
// path as the planners' baseline (`gt-result --anchors`, `retrieve --method size`,
// `evaluate`), so the two rows differ only by the solver.
//
// Units and frames: the room frame of docs/formats.md §1 (metres, +Y up, Box::position the
// centre, Box::size half extents, Box::angle the yaw about +Y). A box's footprint is
// its oriented rectangle in x/z (half extents size.x, size.z, axes the images of +X and
// +Z under yawMatrix(angle)); its y range is position.y ± size.y.
//
// The algorithm, per scene, up to `iterations` passes; a pass starts by counting the
// overlapping pairs and the boxes outside their bounds and stops the loop when both
// are zero:
//  1. Pairs (i < j, in file order; each move applied at once, so later pairs see it).
//     Rooms: two boxes overlap when their y ranges overlap and their footprints
//     overlap by the separating-axis test on the four footprint axes (two a box). The
//     pair is pushed apart along the axis of least penetration, by that penetration
//     plus `gap`, in x/z only. Shelves: the same with +Y as a fifth axis, so items may
//     also be pushed up or down. Box i moves by w_i = V_j / (V_i + V_j) of the push
//     and j by w_j = V_i / (V_i + V_j) (V = volume: the smaller box moves more). The
//     push points from i's centre to j's along the axis; at equal centres j moves to +.
//     Hanging objects (ceiling or pendant lamps, their bottom above what stands under
//     them) take part only where their y range meets another's, which the 3D test
//     already gives: a lamp above a bed is never moved because of it.
//  2. Bounds, box by box.
//     Rooms (and shelves without a structure but with a floor): the footprint must lie
//     in the floor polygon. Up to 8 steps a box, each undoing the worst violation:
//     a footprint corner outside the floor moves onto the floor edge nearest to it,
//     along that edge's inward normal; a floor edge through the footprint's interior
//     (separating-axis test of the edge segment against the footprint, on the edge's
//     normal and the footprint's axes; with every corner inside this is the reflex
//     corner of an L-shaped floor poking in) moves the box by the least of: inward
//     past the edge's line, or along a footprint axis past the edge's end; plus `gap`
//     either way. On a convex floor this is the projection onto the edges' inner
//     half-planes; on a non-convex one only violated edges act, so a box in one arm of
//     an L is not pushed by the lines of the other arm's edges.
//     Shelves with a structure: each item stays inside the box of the structure entry
//     that contains its centre (else the one with the nearest centre): in that box's
//     frame the item's axis-aligned extent (its yaw relative to the box) is clamped
//     into the box shrunk by `gap`; an item wider than the box along an axis is
//     centred on it along that axis.
//
// Guarantees: deterministic (no randomness, no threads: equal inputs give equal
// outputs); only Box::position changes: sizes, yaws, categories, the order of objects,
// the floor, the height and the structure are kept. When `converged` is true no two
// boxes overlap by more than `tolerance` on every axis and every box is inside its
// bounds (up to `tolerance`); otherwise the loop ran out of passes (boxes that do not
// fit together, or a box larger than its room) and the result is the last pass's.
#pragma once

#include <vector>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/json_fwd.h"

namespace voxscene {

struct BoxSolverOptions {
  int iterations = 50;      // passes at most (>= 1)
  float gap = 1e-3f;        // metres left between separated boxes and inside the bounds
  float tolerance = 1e-5f;  // metres of overlap / outside that still count as none
};

struct BoxSolverStats {
  int scenes = 0;
  int objects = 0;
  int passes = 0;                  // passes run (summed over scenes)
  int converged = 0;               // scenes that ended with no overlap and nothing outside
  int overlaps_before = 0, overlaps_after = 0;  // overlapping pairs
  int outside_before = 0, outside_after = 0;    // boxes outside their bounds
  int moved = 0;                   // objects whose position changed
  double max_move = 0;             // metres, the largest distance an object moved
  double mean_move = 0;            // metres, over all objects

  BoxSolverStats& operator+=(const BoxSolverStats& o);
};

Json toJson(const BoxSolverStats& s);

// Moves the objects of one scene as described above. Room types other than "shelf" are
// rooms; a room without a floor gets no bounds step. Throws ConfigError when
// opt.iterations < 1 or gap / tolerance are negative or not finite.
BoxSolverStats solveBoxes(AnchorScene& scene, const BoxSolverOptions& opt = {});
// Every scene, in order; the stats summed.
BoxSolverStats solveBoxes(std::vector<AnchorScene>& scenes, const BoxSolverOptions& opt = {});

// The bounds step (2.) alone, once per box, no pairs: every box outside its bounds
// (the floor polygon; a shelf item its structure entry's box) moved back inside.
// `generate` conditions on these boxes, as a planner's box poking through a wall or out
// of its shelf is an error of the planner, not a place the object can take. A box
// outside whose yaw is within `square_within` radians of squaring it with the floor's
// edges is squared first, and then moved by what it still needs: a yaw error alone
// turns a corner through the wall while the centre is right, and moving the centre
// for it would move the object away from where it belongs. A shelf item keeps its yaw
// and is moved by what its twin squared with the structure box needs. Returns how
// many boxes changed. Box::position changes, and in rooms Box::angle by at most
// `square_within` for a box that was outside.
int pullInsideBounds(AnchorScene& scene, const BoxSolverOptions& opt = {}, float square_within = 0.f);

// The tests of the solver, for callers and tests. Penetration depth (metres) of two
// boxes along their least-penetrating separating axis, 0 when they do not overlap;
// `with_y`: +Y is a candidate axis (shelves); without it the y ranges must overlap but
// the axis is among the footprint axes only.
float boxPenetration(const Box& a, const Box& b, bool with_y);
// How far (metres) the footprint of `box` reaches outside `floor` (x/z, either
// orientation): the largest distance of a footprint corner outside it, or the least
// move that clears a floor edge through the footprint, whichever is larger; 0 when
// inside (no floor: 0).
float footprintOutside(const Box& box, const Polygon2& floor);

}  // namespace voxscene
