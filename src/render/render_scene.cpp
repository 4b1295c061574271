#include "voxscene/render/render_scene.h"

#include <map>
#include <memory>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/obj_io.h"

namespace voxscene {
namespace fs = std::filesystem;

int RenderScene::classIndex(const std::string& cls) {
  for (std::size_t i = 0; i < class_names.size(); ++i)
    if (class_names[i] == cls) return static_cast<int>(i);
  class_names.push_back(cls);
  return static_cast<int>(class_names.size()) - 1;
}

void RenderScene::addMesh(const Mesh& m, const std::string& cls, const glm::vec3& default_colour) {
  const int c = classIndex(cls);
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    triangles.push_back(m.triangles[t] + base);
    triangle_class.push_back(c);
    const int mat = t < m.triangle_material.size() ? m.triangle_material[t] : -1;
    triangle_colour.push_back(mat >= 0 && mat < static_cast<int>(m.materials.size()) ? m.materials[mat].diffuse
                                                                                     : default_colour);
  }
}

void RenderScene::addBox(const Box& b, const std::string& cls, const glm::vec3& colour) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 l((i & 1) ? b.size.x : -b.size.x, (i & 2) ? b.size.y : -b.size.y, (i & 4) ? b.size.z : -b.size.z);
    m.vertices.push_back(b.toWorld(l));
  }
  // Two triangles a face, counter-clockwise seen from outside.
  const int q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : q) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  addMesh(m, cls, colour);
}

Aabb RenderScene::bounds() const {
  Aabb b;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) b.add(vertices[t[k]]);
  return b;
}

RenderScene renderSceneFromRoom(const RoomScene& scene) {
  RenderScene rs = emptyRenderScene(scene);
  auto add = [&](const SceneObject& o) {
    if (o.mesh && !o.mesh->empty())
      rs.addMesh(o.worldMesh(), o.category);
    else
      rs.addBox(o.box, o.category);
  };
  for (const auto& s : scene.structure) add(s);
  for (const auto& o : scene.objects) add(o);
  return rs;
}

RenderScene renderSceneFromResult(const fs::path& path, const ResultRenderOptions& opt) {
  const fs::path file = fs::is_directory(path) ? path / "objects.json" : path;
  const ResultScene res = readResultObjects(file);
  RenderScene rs = emptyRenderScene(res);
  std::map<fs::path, std::shared_ptr<const Mesh>> cache;
  // A mesh of the folder, read once; nullptr (with a warning) where unreadable.
  auto mesh = [&](const std::string& p, const std::string& what) -> std::shared_ptr<const Mesh> {
    const fs::path full = resolveResultPath(file, p);
    auto it = cache.find(full);
    if (it != cache.end()) return it->second;
    std::shared_ptr<const Mesh> m;
    try {
      m = std::make_shared<const Mesh>(readObj(full));
    } catch (const Error& e) {
      spdlog::warn("{}: {}: {} (drawing its box instead)", file.string(), what, e.what());
    }
    cache[full] = m;
    return m;
  };
  for (std::size_t i = 0; i < res.structure.size(); ++i) {
    const ResultStructure& s = res.structure[i];
    std::shared_ptr<const Mesh> m;
    if (!s.mesh.empty()) m = mesh(s.mesh, "structure[" + std::to_string(i) + "]");
    if (m) {
      Mesh w = *m;
      w.transform(boxFitMatrix(m->bounds(), s.box));
      rs.addMesh(w, s.box.category);
    } else {
      rs.addBox(s.box, s.box.category);
    }
  }
  for (const ResultObject& o : res.objects) {
    if (opt.placed_only && o.status != ResultStatus::kPlaced) continue;
    std::shared_ptr<const Mesh> m;
    if (o.asset) m = mesh(o.asset->path, "objects[" + std::to_string(o.index) + "].asset");
    if (m) {
      Mesh w = *m;
      w.transform(*o.matrix);
      rs.addMesh(w, o.category);
    } else if (opt.boxes_for_missing_assets) {
      rs.addBox(o.box ? *o.box : o.anchor, o.category);
    }
  }
  return rs;
}

RenderScene renderSceneFromGrid(const InstanceGrid& grid, const GridRenderOptions& opt) {
  RenderScene rs;
  rs.has_diffuse = false;
  const auto& names = grid.class_names;
  const int structure_cls = [&] {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == "structure") return static_cast<int>(i);
    return -2;
  }();
  const glm::ivec3 lo = grid.lo(), d = grid.dims();
  // Whether a voxel is drawn: occupied, and not room structure when that is skipped.
  auto drawn = [&](const glm::ivec3& ijk) {
    const std::int32_t id = grid.id(ijk);
    if (id == InstanceGrid::kFree) return false;
    if (opt.skip_room_structure && id == InstanceGrid::kStructure && grid.cls(ijk) == structure_cls) return false;
    return true;
  };
  std::vector<int> class_map(names.size() + 1, -1);  // grid class (+1) -> scene class
  auto sceneClass = [&](int c) {
    const std::size_t k = c >= 0 && c < static_cast<int>(names.size()) ? c + 1 : 0;
    if (class_map[k] < 0) class_map[k] = rs.classIndex(k ? names[k - 1] : std::string("unknown"));
    return class_map[k];
  };
  const float s = grid.lattice().voxel_size;
  const glm::vec3 origin = grid.lattice().origin;
  const glm::ivec3 nb[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        const glm::ivec3 ijk = lo + glm::ivec3(x, y, z);
        if (!drawn(ijk)) continue;
        const int c = sceneClass(grid.cls(ijk));
        const glm::vec3 p0 = origin + glm::vec3(ijk) * s;
        for (int f = 0; f < 6; ++f) {
          if (drawn(ijk + nb[f])) continue;
          // The face's plane and its two in-plane axes.
          const int axis = f / 2;
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          glm::vec3 base = p0;
          if (f % 2) base[axis] += s;
          glm::vec3 du(0.f), dv(0.f);
          du[u] = s;
          dv[v] = s;
          const int b = static_cast<int>(rs.vertices.size());
          rs.vertices.insert(rs.vertices.end(), {base, base + du, base + du + dv, base + dv});
          rs.triangles.emplace_back(b, b + 1, b + 2);
          rs.triangles.emplace_back(b, b + 2, b + 3);
          rs.triangle_class.insert(rs.triangle_class.end(), {c, c});
          rs.triangle_colour.insert(rs.triangle_colour.end(), {glm::vec3(0.8f), glm::vec3(0.8f)});
        }
      }
  return rs;
}

}  // namespace voxscene
