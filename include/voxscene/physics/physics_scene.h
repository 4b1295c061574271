// A result folder as rigid bodies (docs/formats.md §5c): each placed object a body at its
// placed model's centre, turned by its yaw, colliding as the compound of its model's
// solid voxels (merged finer where a coarse one reaches into a neighbour's), weighing their volume times its class's density; the floor, walls along
// the floor polygon up to the room's height, and the structure (a shelf's boards, as
// boxes of its mesh's surface voxels) static. Room frame, metres, +Y up.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/polygon.h"
#include "voxscene/io/future_db.h"
#include "voxscene/physics/collision_boxes.h"
#include "voxscene/physics/physics_settings.h"

namespace voxscene {

struct PhysicsBody {
  int index = 0;  // the object's index in objects.json
  std::string category;
  bool fixed = false;       // a class of settings.fixed: welded where it is
  glm::vec3 position{0.f};  // the body frame's origin (room frame)
  float yaw = 0.f;          // the body frame's turn about +Y (box.h's convention)
  CollisionCompound compound;  // in the body frame
  double mass = 0.0;           // kg
  // The visual: the asset's raw_model.obj through `visual_rotation * diag(visual_scale)`,
  // then `visual_offset`, lands in the body frame; empty where its matrix mirrors or
  // shears (what an MJCF mesh cannot take).
  std::filesystem::path visual_mesh;
  glm::mat3 visual_rotation{1.f};
  glm::vec3 visual_scale{1.f}, visual_offset{0.f};
};

// Something that does not move: a wall, a board of a shelf (room frame).
struct StaticBox {
  std::string name;
  CollisionBox box;  // centre and half extents in the frame turned by `yaw` about +Y
  float yaw = 0.f;
  glm::vec2 outward{0.f};  // a wall: its normal (x, z) away from the room; else 0
};

struct PhysicsScene {
  std::string scene_id, room_type;
  float height = 2.8f;
  std::vector<PhysicsBody> bodies;  // the placed objects with a model, in objects.json order
  std::vector<StaticBox> statics;   // walls, then structure
  int skipped = 0;                  // placed objects without a model (not simulated)
  float walls_moved = 0.f;          // the most a wall was moved out (clearWalls), metres
};

// The bodies of `<dir>/objects.json`. With `future`, an object without an asset that
// names its true model (`gt_model_id`, what gt-result writes) is that model fitted to its
// `box`: a ground-truth scene as it stands. Throws IoError naming the file where an asset
// or structure mesh is missing, FormatError for a malformed objects.json, LimitError where
// the scene has more objects than --max-objects (util/limits.h).
PhysicsScene buildPhysicsScene(const std::filesystem::path& dir, const PhysicsSettings& settings,
                               const FutureDatabase* future = nullptr);

// Walls: one box per edge of `floor` (room frame), `thickness` thick, outside the
// polygon, from the floor to `height`.
std::vector<StaticBox> wallBoxes(const Polygon2& floor, float height, float thickness);

// Moves each wall out until no body whose origin is inside `floor` pokes into it, and
// returns the largest move. Planners and real rooms alike put furniture a few
// centimetres into the plaster (R_o counts that); a wall that started inside an object
// would throw it across the room, which says nothing about whether the scene stands.
float clearWalls(std::vector<StaticBox>& walls, const std::vector<PhysicsBody>& bodies, const Polygon2& floor);

}  // namespace voxscene
