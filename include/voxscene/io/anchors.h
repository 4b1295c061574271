// The native anchors format (docs/formats.md §4): one JSON file holding one or more scenes,
// each with its floor, height, fixed structure and the anchors a_i = {p_i, r_i, s_i, y_i}
// that `generate` turns into geometry. Everything in the room frame (docs/formats.md §1):
// metres, +Y up, box position = centre, size = half extents, angle = yaw in radians.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

struct AnchorStructure {
  std::string category;  // e.g. "largeshelf"
  // The mesh, placed like an object: scaled so that its bounding box has half extents
  // box.size, rotated by box.angle, centred at box.position. readAnchors makes a
  // relative path absolute against the anchors file's folder; written as given.
  std::string mesh;
  Box box;  // box.category == category
};

// An object of a planner's file that is no class of the room type (an unknown
// category): not generated, but kept so that the result lists it as rejected.
struct DroppedAnchor {
  std::string name;    // the category as the file writes it
  Box box;             // where the file puts it (room frame; box.category = name)
  std::string reason;  // why, naming the entry and the table consulted
};

struct AnchorScene {
  std::string scene_id;
  std::string room_type;  // bedroom | livingroom | diningroom | library | shelf
  Polygon2 floor;         // room frame, [x, z]; may be empty for shelves
  float height = 2.8f;    // metres
  std::vector<AnchorStructure> structure;
  std::vector<Box> objects;  // Box::category = class of the room type's vocabulary
  // Upstream files only (never written to an anchors file): objects whose category the
  // room type has no class for; `generate` lists them as rejected after the objects.
  std::vector<DroppedAnchor> dropped;
};

struct AnchorReadOptions {
  // Check every category against configs/classes/<room_type>.json (ClassTable::load).
  bool check_categories = true;
};

// Checks one scene: a scene_id usable as a folder name (io/safe_name.h), known room
// type, a floor that is a simple polygon of at least 3 finite vertices with an area
// (empty only for shelves), positive finite height, finite positions and angles, half
// sizes of at least 0.1 mm, and (when `vocabulary` is not null) every category in it.
// Throws FormatError naming `origin`, the scene id, the entry ("objects[3] (double_bed)")
// and the field; LimitError when a floor side, the height, an object's full size or its
// distance from the room's centre exceeds resourceLimits().max_extent.
void validateAnchorScene(const AnchorScene& scene, const std::vector<std::string>* vocabulary,
                         const std::string& origin);

// Scene ids name result folders: throws FormatError "<origin>: scene_id 'X' appears twice
// (...)" at the first repeated one.
void requireUniqueSceneIds(const std::vector<AnchorScene>& scenes, const std::string& origin);

// Parses the JSON of an anchors file (`origin` names it in errors) and validates each
// scene. `heading: [cos, sin]` is accepted in place of `angle`; angles are wrapped to
// [-pi, pi). Relative structure mesh paths stay as written here. Throws FormatError
// (wrong format tag or version, missing or mistyped keys, failed validation) and
// ConfigError (no class table for a room type, when checking categories).
std::vector<AnchorScene> anchorsFromJson(const Json& j, const std::string& origin,
                                         const AnchorReadOptions& opt = {});
// Reads and validates an anchors file; relative structure mesh paths become absolute
// against the file's folder. Throws IoError when unreadable, else as anchorsFromJson.
std::vector<AnchorScene> readAnchors(const std::filesystem::path& path, const AnchorReadOptions& opt = {});

// The JSON of an anchors file. Numbers are rounded to 1e-6 (micrometres, microradians),
// so equal inputs give byte-identical files.
Json anchorsToJson(const std::vector<AnchorScene>& scenes);
// Validates (categories unchecked) and writes atomically (writeJsonFileAtomic).
void writeAnchors(const std::filesystem::path& path, const std::vector<AnchorScene>& scenes);

}  // namespace voxscene
