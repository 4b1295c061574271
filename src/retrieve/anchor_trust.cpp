#include "voxscene/retrieve/anchor_trust.h"

#include <algorithm>
#include <cmath>

#include "voxscene/error.h"
#include "voxscene/layout/box_solver.h"

namespace voxscene {

AnchorStartMode anchorStartModeFromString(const std::string& s) {
  if (s == "auto") return AnchorStartMode::kAuto;
  if (s == "anchors") return AnchorStartMode::kAnchors;
  if (s == "solved") return AnchorStartMode::kSolved;
  throw ConfigError("anchor starts: '" + s + "' is none of auto, anchors, solved");
}

double anchorCrowding(const std::vector<SettleObject>& at_anchors, float pitch) {
  if (at_anchors.size() < 2) return 0.0;
  SettleOptions count;  // no move: the costs where they stand
  count.pitch = pitch;
  count.max_move = 0.f;
  count.max_shrink = 0.f;
  count.max_turn_deg = 0.f;
  count.rounds = 0;
  const std::vector<SettleMove> m = settleObjects(at_anchors, {}, {}, count);
  double sum = 0.0;
  for (const SettleMove& o : m)
    if (o.voxels) sum += static_cast<double>(o.cost_before) / static_cast<double>(o.voxels);
  return sum / static_cast<double>(m.size());
}

AnchorStarts anchorStarts(const std::vector<Box>& anchors, const std::vector<glm::vec3>& voxel_centres,
                          const Polygon2& floor, double crowding, const AnchorTrustOptions& opt) {
  if (voxel_centres.size() != anchors.size())
    throw ConfigError("anchorStarts: " + std::to_string(anchors.size()) + " anchors but " +
                      std::to_string(voxel_centres.size()) + " voxel centres");
  AnchorStarts out;
  out.boxes = anchors;
  out.crowding = crowding;
  if (!(crowding > opt.untrusted)) return out;
  AnchorScene scene;
  scene.room_type = "room";  // any type but a shelf: footprints in x/z, the floor as bounds
  scene.floor = floor;
  scene.objects = anchors;
  solveBoxes(scene);
  out.solved = true;
  out.voxel_weight = std::clamp(opt.voxel_weight, 0.f, 1.f);
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const glm::vec2 a(anchors[i].position.x, anchors[i].position.z);
    glm::vec2 move = glm::vec2(scene.objects[i].position.x, scene.objects[i].position.z) - a;
    const float len = glm::length(move);
    if (len > opt.max_solver_move) move *= std::max(0.f, opt.max_solver_move) / len;
    const glm::vec2 solved = a + move;
    const glm::vec2 start = solved + out.voxel_weight * (glm::vec2(voxel_centres[i].x, voxel_centres[i].z) - solved);
    out.boxes[i].position.x = start.x;
    out.boxes[i].position.z = start.y;
  }
  return out;
}

}  // namespace voxscene
