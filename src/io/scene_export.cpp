#include "voxscene/io/scene_export.h"

#include "voxscene/error.h"
#include "voxscene/io/gltf_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"

namespace voxscene {
namespace fs = std::filesystem;

SceneExportReport exportSceneGlb(const fs::path& dir) {
  const fs::path objects_json = dir / "objects.json";
  const ResultScene scene = readResultObjects(objects_json);
  MeshCache meshes;  // assets repeat within a scene

  SceneExportReport rep;
  std::vector<GltfNode> nodes;
  for (const auto& o : scene.objects) {
    if (o.status != ResultStatus::kPlaced) continue;
    if (!o.asset || !o.matrix) {
      ++rep.skipped;
      continue;
    }
    GltfNode n;
    n.name = std::to_string(o.index) + "_" + o.category;
    n.mesh = *meshes.get(resolveResultPath(objects_json, o.asset->path));
    n.mesh.transform(*o.matrix);
    nodes.push_back(std::move(n));
    ++rep.objects;
  }
  for (std::size_t i = 0; i < scene.structure.size(); ++i) {
    const auto& s = scene.structure[i];
    if (s.mesh.empty()) continue;
    GltfNode n;
    n.name = "structure_" + std::to_string(i);
    n.mesh = *meshes.get(resolveResultPath(objects_json, s.mesh));
    n.mesh.transform(boxFitMatrix(n.mesh.bounds(), s.box));
    nodes.push_back(std::move(n));
    ++rep.structure;
  }
  if (scene.floor.size() >= 3) {
    GltfNode n;
    n.name = "floor";
    for (const auto& p : scene.floor) n.mesh.vertices.emplace_back(p.x, 0.f, p.y);
    // Counter-clockwise in x–z seen from above is clockwise in the x–(−z) image:
    // flip each triangle so its normal points up (+Y).
    for (const auto& t : triangulatePolygon(scene.floor)) n.mesh.triangles.emplace_back(t.x, t.z, t.y);
    n.mesh.materials.push_back(Material{"floor", glm::vec3(0.78f, 0.76f, 0.72f), 1.f});
    n.mesh.triangle_material.assign(n.mesh.triangles.size(), 0);
    nodes.push_back(std::move(n));
    rep.floor = true;
  }
  writeGlb(dir / "scene.glb", nodes);
  return rep;
}

}  // namespace voxscene
