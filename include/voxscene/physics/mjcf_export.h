// A scene's bodies as MJCF (MuJoCo's XML; Isaac Lab imports it): `scene.xml` of a result
// folder (docs/formats.md §5c). MJCF is z-up: the room frame's (x, y, z) is written as
// (x, -z, y), gravity along -z. Collision: each object's boxes (group 3), the floor plane,
// the walls (group 2) and the structure's boxes; visuals: the placed CAD meshes (group 1,
// no collision, no mass).
#pragma once

#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "voxscene/physics/physics_scene.h"

namespace voxscene {

// The room frame's point or direction in MJCF's z-up frame.
glm::vec3 toMjcfFrame(const glm::vec3& room);
glm::vec3 fromMjcfFrame(const glm::vec3& mjcf);
// An orientation given in MJCF's frame, in the room frame.
glm::mat3 fromMjcfFrame(const glm::mat3& mjcf_turn);

// The most contacts a scene.xml preallocates. MuJoCo 2.2 allocates its constraint rows
// (4 a contact) squared: 3000 contacts are 1.2 GB; a few more and it cannot make the
// simulation's data at all (its sizes overflow). Where a scene runs past them, contacts
// are dropped and physics.json counts MuJoCo's warnings.
constexpr int kMaxMujocoContacts = 3000;
// MuJoCo's constraint rows preallocated a contact (njmax = this times nconmax).
constexpr int kMujocoRowsPerContact = 4;

// The MJCF text of `scene`; visual meshes are the files named by `visuals` (a body index
// -> OBJ path that MuJoCo loads; bodies without one get visible boxes instead).
std::string mjcfText(const PhysicsScene& scene, const PhysicsSettings& settings,
                     const std::vector<std::filesystem::path>& visuals);

// MuJoCo refuses about a quarter of the catalogs' OBJ files ("faces have inconsistent
// orientation"); this writes the mesh at `raw_obj` once into `mesh_dir` as a triangle
// soup (no shared edges), each triangle facing away from the mesh's centre, and returns
// its path. Reused while the source file's size and time are unchanged.
std::filesystem::path mujocoVisualMesh(const std::filesystem::path& raw_obj, const std::filesystem::path& mesh_dir);

// Writes `<dir>/scene.xml` (atomically) with the visuals in `mesh_dir` (empty: the user's
// cache, <cache>/mjcf-meshes); returns its path.
std::filesystem::path writeSceneMjcf(const std::filesystem::path& dir, const PhysicsScene& scene,
                                     const PhysicsSettings& settings, const std::filesystem::path& mesh_dir = {});

}  // namespace voxscene
