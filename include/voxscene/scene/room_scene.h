// One room (or one shelf) as every stage sees it: what `synth` writes and the 3D-FRONT
// reader returns. Everything is in the room frame (docs/formats.md §1), metres, +Y up.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/geometry/polygon.h"

namespace voxscene {

struct SceneObject {
  std::string category;   // class name of the room type's vocabulary (e.g. "double_bed")
  std::string model_id;   // 3D-FUTURE jid, or empty for inline geometry
  std::string mesh_path;  // the raw_model.obj it came from, if any
  std::string instance_id;
  // Raw model vertices -> room frame (3D-FRONT: translate(pos - centroid) * R(rot) * scale).
  glm::mat4 transform{1.f};
  // The mesh in its own (raw, canonical) frame; shared between instances of one model.
  std::shared_ptr<const Mesh> mesh;
  // ATISS box: centre, half extents and yaw of the placed model's bounding box.
  Box box;

  // The mesh with `transform` applied.
  Mesh worldMesh() const;
};

struct RoomScene {
  std::string scene_id;    // e.g. "<house uid>_<room instanceid>"
  std::string room_type;   // bedroom | livingroom | diningroom | library | shelf
  std::string raw_type;    // the dataset's own type string (e.g. "MasterBedroom")
  Polygon2 floor;          // room frame, counter-clockwise, may be empty for shelves
  float height = 2.8f;     // metres, floor to ceiling
  glm::vec3 floor_centroid{0.f};  // house frame -> room frame offset (x, 0, z)
  std::vector<SceneObject> structure;  // fixed geometry (shelf body, ...)
  std::vector<SceneObject> objects;    // the generation targets
};

}  // namespace voxscene
