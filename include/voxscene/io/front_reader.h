// 3D-FRONT houses (docs/formats.md §2) -> RoomScenes in the room frame (docs/formats.md §1),
// with classes from the 3D-FUTURE category through a ClassTable.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/io/class_table.h"
#include "voxscene/io/future_db.h"
#include "voxscene/scene/room_scene.h"

namespace voxscene {

struct FrontReadOptions {
  // bedroom | livingroom | diningroom | library | shelf: selects rooms by substring of
  // the lower-cased dataset type (roomTypeMatches). Anything else is a ConfigError.
  // In shelf rooms, objects of class largeshelf go to RoomScene::structure.
  std::string room_type;
  float default_height = 2.8f;  // metres, for rooms with no Ceiling/Wall mesh
  // Attach the raw meshes to the objects (shared via the database cache). When false,
  // objects get only transform and box (the OBJ is still read once for its bounds).
  bool load_meshes = true;
};

// Why a child of a selected room did not become an object (none of these is an error).
enum class FrontSkipReason {
  kInvalid,          // furniture entry with `valid` missing or false, or without a jid
  kMissingJid,       // jid not in the 3D-FUTURE database
  kUnknownCategory,  // the model's category has no class in this room type
  kMeshUnreadable,   // raw_model.obj missing or unparseable
  kUnresolvedRef,    // `ref` names neither a furniture nor a mesh uid
};
const char* toString(FrontSkipReason r);

struct FrontSkip {
  std::string scene_id;  // the room's scene id
  std::string where;     // JSON path of the child, e.g. "scene.room[0].children[3]"
  std::string ref, jid;
  FrontSkipReason reason;
  std::string detail;  // the category, the error message, ...
};

struct FrontRoomCount {
  std::string scene_id;
  std::string raw_type;
  int objects = 0;  // objects kept
  int skipped = 0;  // children skipped (FrontSkip entries of this room)
};

// What readFrontHouse did; calls append, so one report can cover a whole dataset.
struct FrontReadReport {
  int houses = 0;
  int rooms_seen = 0;  // rooms in the houses, any type
  std::vector<FrontRoomCount> rooms;  // rooms returned
  std::vector<FrontSkip> skipped;
  std::vector<std::string> rooms_without_floor;  // selected, but no Floor mesh: dropped

  int count(FrontSkipReason r) const;
  // One summary line, then one line per room.
  std::string toString() const;
};

// Reads one house and returns its rooms of `opt.room_type`, in file order.
// Each scene: scene_id "<house uid or file stem>_<room instanceid>", raw_type the
// dataset's type, floor the outline of the room's Floor meshes (largest boundary loop,
// counter-clockwise) in the room frame, floor_centroid the house -> room offset, height
// the max y of its Ceiling/WallInner/WallOuter meshes (else opt.default_height).
// Each object: transform = translate(pos - centroid) * R(rot) * scale, box = the raw
// model's bbox through that transform (centre, half extents * |scale|, yaw of rot).
// Architecture children ignore their pos/rot/scale: mesh xyz are in the house frame.
// Throws IoError when the file is missing, FormatError naming the file and JSON path
// for malformed content (syntax, wrong types, NaN/inf in pos/rot/scale/xyz, bad face
// indices, a floor outline that is not a simple polygon), ConfigError for a bad room type
// or a `table` whose roomType() is not `opt.room_type`.
// `report` may be null.
std::vector<RoomScene> readFrontHouse(const std::filesystem::path& house_json,
                                      const FutureDatabase& db, const ClassTable& table,
                                      const FrontReadOptions& opt,
                                      FrontReadReport* report = nullptr);

// `path` itself when it is a file, else every *.json directly inside it, sorted by name.
// Throws IoError when it is neither.
std::vector<std::filesystem::path> listFrontHouses(const std::filesystem::path& path);

}  // namespace voxscene
