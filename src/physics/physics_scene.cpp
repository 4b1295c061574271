#include "voxscene/physics/physics_scene.h"

#include <cmath>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/geometry/box.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/layout/box_solver.h"
#include "voxscene/util/limits.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

constexpr int kStructureMaxBoxes = 1024;  // a shelf body is a few hundred; this bounds a bad mesh

// `mesh` (room frame) in the frame turned by `yaw` about +Y through `origin`.
Mesh unturned(Mesh mesh, float yaw, const glm::vec3& origin) {
  const glm::mat3 back = yawMatrix(-yaw);
  for (auto& v : mesh.vertices) v = back * (v - origin);
  return mesh;
}

// The visual's placement in the body frame: the linear part of `matrix` split into a
// rotation and per-axis scales (what an MJCF mesh takes); none where it mirrors or shears.
void placeVisual(PhysicsBody& body, const glm::mat4& matrix, const fs::path& mesh_path) {
  const glm::mat3 linear(matrix);
  glm::mat3 rotation;
  for (int a = 0; a < 3; ++a) {
    body.visual_scale[a] = glm::length(linear[a]);
    rotation[a] = body.visual_scale[a] > 0.f ? linear[a] / body.visual_scale[a] : glm::vec3(0.f);
  }
  const glm::mat3 gram = glm::transpose(rotation) * rotation;
  bool orthonormal = true;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) orthonormal = orthonormal && std::abs(gram[c][r] - (r == c ? 1.f : 0.f)) < 1e-3f;
  if (!orthonormal || glm::determinant(linear) < 0.f) return;  // MuJoCo refuses a mirrored mesh
  const glm::mat3 back = yawMatrix(-body.yaw);
  body.visual_mesh = mesh_path;
  body.visual_rotation = back * rotation;
  body.visual_offset = back * (glm::vec3(matrix[3]) - body.position);
}

// The body of a placed object, and (`local`) its placed model in the body frame, for
// refineTouching.
PhysicsBody objectBody(const ResultObject& o, const Mesh& raw, const fs::path& mesh_path, bool shelf,
                       const PhysicsSettings& s, Mesh& local) {
  PhysicsBody body;
  body.index = o.index;
  body.category = o.category;
  body.fixed = s.fixed.count(o.category) > 0;
  Mesh placed = raw;
  placed.transform(*o.matrix);
  body.yaw = yawFromMatrix(glm::mat3(*o.matrix));
  // The body's origin: the centre of the placed model's bounds in its own turned frame.
  local = unturned(std::move(placed), body.yaw, glm::vec3(0.f));
  const Aabb b = local.bounds();
  const glm::vec3 centre = 0.5f * (b.lo + b.hi);
  for (auto& v : local.vertices) v -= centre;
  body.position = yawMatrix(body.yaw) * centre;
  body.compound = collisionCompound(local, s.objectPitch(shelf), s.max_boxes);
  body.mass = body.compound.volume * s.densityOf(o.category);
  placeVisual(body, *o.matrix, mesh_path);
  return body;
}

// A body's compound as boxes of the room frame.
std::vector<Box> roomBoxes(const PhysicsBody& body) {
  std::vector<Box> out;
  const glm::mat3 turn = yawMatrix(body.yaw);
  for (const CollisionBox& c : body.compound.boxes) {
    Box b;
    b.position = body.position + turn * c.centre;
    b.size = c.half;
    b.angle = body.yaw;
    out.push_back(b);
  }
  return out;
}

// Whether a box of one reaches more than `tolerance` (metres) into a box of the other
// (boxPenetration: the y range and the footprints' separating axes).
bool compoundsInterpenetrate(const std::vector<Box>& a, const std::vector<Box>& b, float tolerance) {
  for (const Box& x : a)
    for (const Box& y : b)
      if (boxPenetration(x, y, /*with_y=*/true) > tolerance) return true;
  return false;
}

// A compound merged coarser than `pitch` is up to a few centimetres bigger than its
// model where the model is curved; where such boxes reach into a neighbour's, the
// first step pushes the two apart. Each such body whose compound reaches into another's
// is merged again with up to settings.max_boxes_touching boxes.
void refineTouching(std::vector<PhysicsBody>& bodies, const std::vector<Mesh>& local, float pitch,
                    const PhysicsSettings& s) {
  constexpr float kTolerance = 1e-3f;  // a millimetre: resting contact is not a conflict
  std::vector<std::vector<Box>> boxes;
  std::vector<char> coarse, touching(bodies.size(), 0);
  for (const PhysicsBody& b : bodies) {
    boxes.push_back(roomBoxes(b));
    coarse.push_back(b.compound.pitch > pitch);
  }
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j)
      if ((coarse[i] || coarse[j]) && compoundsInterpenetrate(boxes[i], boxes[j], kTolerance))
        touching[i] = touching[j] = 1;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!touching[i] || !coarse[i]) continue;
    bodies[i].compound = collisionCompound(local[i], pitch, s.max_boxes_touching);
    bodies[i].mass = bodies[i].compound.volume * s.densityOf(bodies[i].category);
  }
}

// The structure (a shelf's body) as static boxes of its mesh's surface voxels (filled,
// a closed compartment would be solid where its items stand); an entry without a mesh is
// its box.
void addStructure(const ResultScene& scene, const fs::path& objects_json, const PhysicsSettings& s,
                  MeshCache& meshes, PhysicsScene& out) {
  for (std::size_t i = 0; i < scene.structure.size(); ++i) {
    const ResultStructure& st = scene.structure[i];
    const std::string name = "structure_" + std::to_string(i);
    if (st.mesh.empty()) {
      out.statics.push_back({name, {st.box.position, st.box.size}, st.box.angle});
      continue;
    }
    Mesh mesh = *meshes.get(resolveResultPath(objects_json, st.mesh));
    mesh.transform(boxFitMatrix(mesh.bounds(), st.box));
    const CollisionCompound c =
        collisionCompound(unturned(std::move(mesh), st.box.angle, st.box.position), s.structure_pitch, kStructureMaxBoxes,
                          /*fill_interior=*/false);
    const glm::mat3 turn = yawMatrix(st.box.angle);
    for (std::size_t k = 0; k < c.boxes.size(); ++k)
      out.statics.push_back({name + "_" + std::to_string(k),
                             {st.box.position + turn * c.boxes[k].centre, c.boxes[k].half},
                             st.box.angle});
  }
}

}  // namespace

std::vector<StaticBox> wallBoxes(const Polygon2& floor, float height, float thickness) {
  std::vector<StaticBox> walls;
  if (floor.size() < 3) return walls;
  for (std::size_t i = 0; i < floor.size(); ++i) {
    const glm::vec2 a = floor[i], b = floor[(i + 1) % floor.size()];
    const glm::vec2 e = b - a;
    const float len = glm::length(e);
    if (len <= 0.f) continue;
    const glm::vec2 mid = 0.5f * (a + b);
    glm::vec2 out(e.y / len, -e.x / len);
    if (pointInPolygon(floor, mid + 1e-3f * out)) out = -out;  // whichever way the polygon winds
    const glm::vec2 c = mid + 0.5f * thickness * out;
    // Longer by a thickness at each end, so that the walls close the corners.
    walls.push_back({"wall_" + std::to_string(i),
                     {glm::vec3(c.x, 0.5f * height, c.y), glm::vec3(0.5f * len + thickness, 0.5f * height, 0.5f * thickness)},
                     std::atan2(-e.y, e.x),
                     out});
  }
  return walls;
}

float clearWalls(std::vector<StaticBox>& walls, const std::vector<PhysicsBody>& bodies, const Polygon2& floor) {
  float most = 0.f;
  for (StaticBox& wall : walls) {
    if (wall.outward == glm::vec2(0.f)) continue;
    const glm::vec2 centre(wall.box.centre.x, wall.box.centre.z);
    const glm::vec2 along(-wall.outward.y, wall.outward.x);
    const glm::vec2 inner = centre - wall.box.half.z * wall.outward;
    float depth = 0.f;
    for (const PhysicsBody& b : bodies) {
      if (!pointInPolygon(floor, glm::vec2(b.position.x, b.position.z))) continue;
      const glm::mat3 turn = yawMatrix(b.yaw);
      for (const CollisionBox& box : b.compound.boxes)
        for (int k = 0; k < 8; ++k) {
          const glm::vec3 corner(k & 1 ? box.half.x : -box.half.x, 0.f, k & 2 ? box.half.z : -box.half.z);
          const glm::vec3 p = b.position + turn * (box.centre + corner);
          const glm::vec2 q(p.x, p.z);
          if (std::abs(glm::dot(q - centre, along)) <= wall.box.half.x) depth = std::max(depth, glm::dot(q - inner, wall.outward));
        }
    }
    if (depth <= 0.f) continue;
    depth += 1e-3f;  // and a millimetre of air
    wall.box.centre += glm::vec3(wall.outward.x, 0.f, wall.outward.y) * depth;
    most = std::max(most, depth);
  }
  return most;
}

PhysicsScene buildPhysicsScene(const fs::path& dir, const PhysicsSettings& settings, const FutureDatabase* future) {
  const fs::path objects_json = dir / "objects.json";
  const Json raw = readJsonFile(objects_json);
  ResultScene scene = resultSceneFromJson(raw, objects_json.string());
  if (future)  // ground truth: the true models where the folder has none
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      ResultObject& o = scene.objects[i];
      const Json& jo = raw.at("objects")[i];
      if (o.asset || !o.box || !jo.contains("gt_model_id") || !jo["gt_model_id"].is_string()) continue;
      const FutureModel* m = future->find(jo["gt_model_id"].get<std::string>());
      if (!m) continue;
      o.asset = ResultAsset{m->model_id, fs::absolute(m->obj_path).string(), std::nullopt};
      o.matrix = boxFitMatrix(future->modelBounds(m->model_id), *o.box);
    }
  if (scene.objects.size() > resourceLimits().max_objects)
    throw LimitError(objects_json.string() + ": " + std::to_string(scene.objects.size()) +
                     " objects, more than --max-objects " + std::to_string(resourceLimits().max_objects));
  PhysicsScene out;
  out.scene_id = scene.scene_id;
  out.room_type = scene.room_type;
  out.height = scene.height;
  const bool shelf = scene.room_type == "shelf";
  MeshCache meshes;
  std::vector<Mesh> local_meshes;  // each body's model in its frame, for refineTouching
  for (const ResultObject& o : scene.objects) {
    if (o.status != ResultStatus::kPlaced) continue;
    if (!o.asset || !o.matrix) {
      ++out.skipped;
      continue;
    }
    const fs::path mesh_path = resolveResultPath(objects_json, o.asset->path);
    Mesh local;
    PhysicsBody body = objectBody(o, *meshes.get(mesh_path), mesh_path, shelf, settings, local);
    if (body.compound.boxes.empty()) {
      spdlog::warn("{}: objects[{}] ({}): its model has no solid voxel; not simulated", objects_json.string(),
                   o.index, o.category);
      ++out.skipped;
      continue;
    }
    out.bodies.push_back(std::move(body));
    local_meshes.push_back(std::move(local));
  }
  refineTouching(out.bodies, local_meshes, settings.objectPitch(shelf), settings);
  if (!shelf) {
    const Polygon2 floor = normalisePolygon(scene.floor);
    out.statics = wallBoxes(floor, scene.height, settings.wall_thickness);
    out.walls_moved = clearWalls(out.statics, out.bodies, floor);
  }
  addStructure(scene, objects_json, settings, meshes, out);
  return out;
}

}  // namespace voxscene
