// Wavefront OBJ with MTL colours (tinyobjloader underneath). Quads and n-gons are
// triangulated; every triangle keeps its material's diffuse colour.
#pragma once

#include <filesystem>
#include <map>
#include <memory>

#include "voxscene/geometry/mesh.h"

namespace voxscene {

struct ObjReadReport {
  std::size_t dropped_triangles = 0;  // non-finite or zero-area, removed
  std::string warnings;               // from the parser (missing MTL, ...)
};

// Reads an OBJ. Materials are looked up beside the file. Throws IoError when the file
// cannot be read, FormatError when it cannot be parsed or holds no triangle.
Mesh readObj(const std::filesystem::path& path, ObjReadReport* report = nullptr);

// OBJ files read once each: scenes repeat their assets, and runs their scenes.
class MeshCache {
 public:
  // The mesh at `path` (readObj's errors, the first time it is asked for).
  std::shared_ptr<const Mesh> get(const std::filesystem::path& path);

 private:
  std::map<std::filesystem::path, std::shared_ptr<const Mesh>> meshes_;
};

// Writes `mesh` as OBJ plus an MTL of the same stem (atomically, both files).
void writeObj(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace voxscene
