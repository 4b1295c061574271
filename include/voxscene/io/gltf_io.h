// glTF 2.0 scenes: writing binary .glb (scene.glb of docs/formats.md §5) and reading .gltf /
// .glb assets. tinygltf stays inside gltf_io.cpp.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/mesh.h"

namespace voxscene {

// One node: a mesh in the node's local frame and the node's transform into the scene
// frame (v_scene = transform · v_local; column-major glm, metres, +Y up).
struct GltfNode {
  std::string name;
  Mesh mesh;
  glm::mat4 transform{1.f};
};

// Writes a binary glTF (GLB) atomically: one root node per element of `nodes` (in order,
// named by GltfNode::name, with `transform` as its matrix unless identity), one glTF mesh
// per node, one primitive per material used (triangles grouped by material in order of
// first use, their order kept within a material; triangles with material -1 form a
// primitive without material), one glTF material per Mesh material
// (pbrMetallicRoughness.baseColorFactor = [diffuse, opacity], metallic 0, roughness 1,
// alphaMode BLEND when opacity < 1, double-sided). Attributes: POSITION (float VEC3 with
// min/max; all of the mesh's vertices, shared by its primitives) and NORMAL (area-weighted
// per-vertex normals, +Y where undefined); indices UNSIGNED_INT. A node with an empty mesh
// is written without a mesh. Throws FormatError naming the node when a vertex is not
// finite or an index is out of range, IoError when the file cannot be written.
void writeGlb(const std::filesystem::path& path, const std::vector<GltfNode>& nodes);

// Reads a .glb (by extension, case-insensitive) or a .gltf (external or data-URI
// buffers; images are not decoded). Every node of the default scene (else the first
// scene, else every root node) that holds a mesh gives one GltfNode, depth first: its
// name (or "node_<index>"), the triangles of every TRIANGLES primitive of its mesh
// (other modes are skipped; primitives sharing a POSITION accessor share vertices), each
// triangle's material from the primitive's material (baseColorFactor rgb -> diffuse,
// alpha -> opacity; -1 without material), and the transform composed from the root
// down (matrix, else translation · rotation · scale). Vertices stay in the node's local
// frame. Throws IoError when unreadable, FormatError naming the file and accessor when
// malformed.
std::vector<GltfNode> readGltf(const std::filesystem::path& path);

}  // namespace voxscene
