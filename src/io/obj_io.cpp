#include "voxscene/io/obj_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>
#include <tiny_obj_loader.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {
// tinyobjloader reads a coordinate it cannot parse ("nan", "a") as 0, silently: check
// every vertex line first. Each needs 3 coordinates (an optional w or r g b may follow),
// all finite numbers.
void checkVertexLines(const fs::path& path, const std::string& text) {
  std::size_t line = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t end = std::min(text.find('\n', i), text.size());
    ++line;
    if (end - i >= 2 && text[i] == 'v' && (text[i + 1] == ' ' || text[i + 1] == '\t')) {
      std::istringstream fields(text.substr(i + 2, end - i - 2));
      std::string tok;
      int n = 0;
      while (fields >> tok) {
        if (tok[0] == '#') break;
        char* stop = nullptr;
        const double v = std::strtod(tok.c_str(), &stop);
        if (stop == tok.c_str() || *stop != '\0' || !std::isfinite(v))
          throw FormatError(path.string() + ": line " + std::to_string(line) + ": vertex coordinate '" +
                            tok.substr(0, 40) + "' is not a finite number");
        ++n;
      }
      if (n < 3)
        throw FormatError(path.string() + ": line " + std::to_string(line) + ": a vertex needs 3 coordinates, got " +
                          std::to_string(n));
    }
    i = end + 1;
  }
}

// tinyobjloader opens every file an `mtllib` line names, joined to the OBJ's folder,
// and reads it to the end: "mtllib ../../../dev/zero" (or a FIFO) never ends. Only a
// regular file (or none: a missing MTL is a warning) may be named.
void rejectSpecialMaterialFiles(const fs::path& path, const std::string& text) {
  std::istringstream lines(text);
  std::string l;
  for (std::size_t line = 1; std::getline(lines, l); ++line) {
    std::istringstream words(l);
    std::string word;
    if (!(words >> word) || word != "mtllib") continue;
    while (words >> word) {
      const fs::path mtl = path.parent_path() / word;
      std::error_code ec;
      const fs::file_status st = fs::status(mtl, ec);
      if (!ec && fs::exists(st) && !fs::is_regular_file(st))
        throw FormatError(path.string() + ": line " + std::to_string(line) + ": mtllib '" + word +
                          "' is not a regular file");
    }
  }
}
}  // namespace

Mesh readObj(const fs::path& path, ObjReadReport* report) {
  if (!fs::is_regular_file(path)) throw IoError("mesh not found: " + path.string());
  const std::string text = readFileBytes(path);
  checkVertexLines(path, text);
  rejectSpecialMaterialFiles(path, text);
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = true;
  cfg.vertex_color = false;
  cfg.mtl_search_path = path.parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path.string(), cfg))
    throw FormatError(path.string() + ": cannot parse OBJ: " + reader.Error());

  const auto& attrib = reader.GetAttrib();
  Mesh mesh;
  mesh.vertices.reserve(attrib.vertices.size() / 3);
  for (std::size_t i = 0; i + 2 < attrib.vertices.size(); i += 3)
    mesh.vertices.emplace_back(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
  for (const auto& m : reader.GetMaterials()) {
    Material mat;
    mat.name = m.name;
    mat.diffuse = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
    mat.opacity = m.dissolve;
    mesh.materials.push_back(mat);
  }
  const int nverts = static_cast<int>(mesh.vertices.size());
  for (const auto& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      if (shape.mesh.num_face_vertices[f] != 3 || 3 * f + 2 >= idx.size()) continue;
      glm::ivec3 t(idx[3 * f].vertex_index, idx[3 * f + 1].vertex_index, idx[3 * f + 2].vertex_index);
      if (t.x < 0 || t.y < 0 || t.z < 0 || t.x >= nverts || t.y >= nverts || t.z >= nverts)
        throw FormatError(path.string() + ": face " + std::to_string(f) + " of shape '" + shape.name +
                          "' references a vertex out of range");
      int mat = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      if (mat >= static_cast<int>(mesh.materials.size())) mat = -1;
      mesh.triangles.push_back(t);
      mesh.triangle_material.push_back(mat);
    }
  }
  const std::size_t dropped = mesh.removeDegenerate(0.f);
  if (report) {
    report->dropped_triangles = dropped;
    report->warnings = reader.Warning();
  }
  if (mesh.empty())
    throw FormatError(path.string() + ": no valid triangle (empty mesh" +
                      (dropped ? ", " + std::to_string(dropped) + " degenerate or non-finite dropped" : std::string()) +
                      ")");
  return mesh;
}

void writeObj(const fs::path& path, const Mesh& mesh) {
  fs::path mtl = path;
  mtl.replace_extension(".mtl");
  std::ostringstream m;
  for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
    const auto& mat = mesh.materials[i];
    m << "newmtl " << (mat.name.empty() ? "m" + std::to_string(i) : mat.name) << "\n"
      << "Kd " << mat.diffuse.r << " " << mat.diffuse.g << " " << mat.diffuse.b << "\n"
      << "d " << mat.opacity << "\n\n";
  }
  std::ostringstream o;
  o.precision(7);
  if (!mesh.materials.empty()) o << "mtllib " << mtl.filename().string() << "\n";
  for (const auto& v : mesh.vertices) o << "v " << v.x << " " << v.y << " " << v.z << "\n";
  int current = -2;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const int mat = i < mesh.triangle_material.size() ? mesh.triangle_material[i] : -1;
    if (mat != current && mat >= 0) {
      const auto& name = mesh.materials[mat].name;
      o << "usemtl " << (name.empty() ? "m" + std::to_string(mat) : name) << "\n";
    }
    current = mat;
    const auto& t = mesh.triangles[i];
    o << "f " << t.x + 1 << " " << t.y + 1 << " " << t.z + 1 << "\n";
  }
  if (!mesh.materials.empty()) writeFileAtomic(mtl, m.str());
  writeFileAtomic(path, o.str());
}

std::shared_ptr<const Mesh> MeshCache::get(const fs::path& path) {
  auto it = meshes_.find(path);
  if (it == meshes_.end()) it = meshes_.emplace(path, std::make_shared<const Mesh>(readObj(path))).first;
  return it->second;
}

}  // namespace voxscene
