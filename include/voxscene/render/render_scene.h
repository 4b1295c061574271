// What the renderer draws: triangles in the room frame (metres, +Y up) with a class
// and a diffuse colour each, plus the floor polygon (drawn by the renderer itself, not
// as triangles). Builders from a RoomScene (3D-FRONT reader, synth), a result folder
// (docs/formats.md §5) and an instance grid (voxel cubes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/scene/room_scene.h"
#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

struct RenderScene {
  std::string scene_id;
  std::string room_type;
  Polygon2 floor;       // [x, z] room frame; empty: no floor (shelves, bare grids)
  float height = 2.8f;  // metres
  std::vector<glm::vec3> vertices;    // [V] room frame, metres
  std::vector<glm::ivec3> triangles;  // [T]
  std::vector<std::int32_t> triangle_class;  // [T] index into class_names
  std::vector<glm::vec3> triangle_colour;    // [T] linear RGB diffuse in [0,1]
  std::vector<std::string> class_names;
  // False where the colours carry no information (voxel grids): persp then shades the
  // class colours.
  bool has_diffuse = true;

  std::size_t triangleCount() const { return triangles.size(); }
  // Index of a class name, appended when new.
  int classIndex(const std::string& cls);
  // Appends a mesh (already in the room frame) as class `cls`; triangles take their
  // material's diffuse colour, or `default_colour` where they have none.
  void addMesh(const Mesh& m, const std::string& cls, const glm::vec3& default_colour = glm::vec3(0.8f));
  // Appends the 12 triangles of an oriented box.
  void addBox(const Box& b, const std::string& cls, const glm::vec3& colour = glm::vec3(0.8f));
  // Bounds of the triangles' vertices (empty when there are none).
  Aabb bounds() const;
};

// A render scene holding only the room of `scene`: any scene type with scene_id,
// room_type, floor and height (RoomScene, AnchorScene, ResultScene).
template <class Scene>
RenderScene emptyRenderScene(const Scene& scene) {
  RenderScene rs;
  rs.scene_id = scene.scene_id;
  rs.room_type = scene.room_type;
  rs.floor = scene.floor;
  rs.height = scene.height;
  return rs;
}

// Every object and structure mesh of `scene` (objects without a mesh: their box).
RenderScene renderSceneFromRoom(const RoomScene& scene);

struct ResultRenderOptions {
  bool boxes_for_missing_assets = true;  // objects without asset: their box (else skipped)
  bool placed_only = true;               // skip objects whose status is not "placed"
};
// A result folder's objects.json (`path`: the folder or the file). Objects with an
// asset: its raw_model.obj through `matrix`; without: `box` (else `anchor`) as a box,
// or skipped. Structure: its mesh fitted to its box, or the box. Throws IoError /
// FormatError naming the file; an unreadable asset mesh is a warning and its box.
RenderScene renderSceneFromResult(const std::filesystem::path& path, const ResultRenderOptions& opt = {});

struct GridRenderOptions {
  // Skip structure voxels of class "structure" (the walls/outside of a room grid,
  // which would hide the room from above). Structure of another class (a shelf's
  // "largeshelf") is drawn either way.
  bool skip_room_structure = true;
};
// Voxel cubes: the exposed faces of every occupied voxel, coloured by class
// (grid.class_names; an out-of-range class becomes "unknown"). Exact: one square of
// the voxel's size per exposed face.
RenderScene renderSceneFromGrid(const InstanceGrid& grid, const GridRenderOptions& opt = {});

}  // namespace voxscene
