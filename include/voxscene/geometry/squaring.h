// Squaring a yaw with walls: the turns that make a box's axes parallel to edges of a
// polygon (a room's floor; a shelf's footprint). Planners err on yaw by a few degrees,
// and a long object standing against a wall then swings a corner through it; people
// place furniture square to the walls.
#pragma once

#include <vector>

#include "voxscene/geometry/polygon.h"

namespace voxscene {

// The turns (radians, added to `angle`: yawMatrix(angle + t)) that square a box of yaw
// `angle` with an edge of `edges` (its +X axis parallel or perpendicular to the edge),
// each at most `max_turn`, smallest first, without repeats. Empty when the box is square
// with an edge already (within 1e-4 rad: it needs no turn), when max_turn <= 0, or when
// no edge is near enough.
std::vector<float> squaringTurns(float angle, const Polygon2& edges, float max_turn);

}  // namespace voxscene
