#include "voxscene/physics/mjcf_export.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include <glm/gtc/quaternion.hpp>

#include "voxscene/error.h"
#include "voxscene/geometry/box.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/render/palette.h"
#include "voxscene/util/checksum.h"
#include "voxscene/util/data_dir.h"
#include "voxscene/util/text.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

// Room (x, y, z) -> MJCF (x, -z, y): a turn of +90 degrees about x.
const glm::mat3 kToMjcf(glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, -1, 0));

std::string vec(const glm::vec3& v) {
  std::ostringstream o;
  o << std::setprecision(7) << v.x << ' ' << v.y << ' ' << v.z;
  return o.str();
}

// MuJoCo's quaternion order: w x y z.
std::string quat(const glm::mat3& rotation) {
  const glm::quat q = glm::normalize(glm::quat_cast(rotation));
  std::ostringstream o;
  o << std::setprecision(7) << q.w << ' ' << q.x << ' ' << q.y << ' ' << q.z;
  return o.str();
}

// A yaw about the room's +Y is a turn about MJCF's +Z.
std::string yawQuat(float yaw) { return quat(kToMjcf * yawMatrix(yaw) * glm::transpose(kToMjcf)); }

// Half extents along the room frame's axes as MJCF's (x, z, y).
std::string halfSize(const glm::vec3& h) { return vec(glm::vec3(h.x, h.z, h.y)); }

std::string rgba(Rgb8 c, float alpha) {
  std::ostringstream o;
  o << std::setprecision(3) << c.r / 255.f << ' ' << c.g / 255.f << ' ' << c.b / 255.f << ' ' << alpha;
  return o.str();
}

void writeBody(std::ostream& x, const PhysicsBody& b, const PhysicsSettings& s, const fs::path& visual,
               const Palette& palette) {
  const std::string name = "object_" + std::to_string(b.index);
  const Rgb8 colour = palette.colour(b.category);
  x << "    <body name=\"" << name << "\" pos=\"" << vec(toMjcfFrame(b.position)) << "\" quat=\"" << yawQuat(b.yaw)
    << "\">\n";
  x << "      <!-- " << markupEscaped(b.category) << ": " << b.compound.boxes.size() << " boxes at "
    << b.compound.pitch << " m, " << b.mass << " kg" << (b.fixed ? ", fixed" : "") << " -->\n";
  if (!b.fixed) x << "      <freejoint name=\"" << name << "\"/>\n";
  const double density = s.densityOf(b.category);
  const char* group = visual.empty() ? "0" : "3";  // without a visual the boxes are what one sees
  for (std::size_t k = 0; k < b.compound.boxes.size(); ++k) {
    const CollisionBox& c = b.compound.boxes[k];
    x << "      <geom name=\"" << name << "_box_" << k << "\" type=\"box\" pos=\"" << vec(toMjcfFrame(c.centre))
      << "\" size=\"" << halfSize(c.half) << "\" density=\"" << density << "\" group=\"" << group
      << "\" rgba=\"" << rgba(colour, 1.f) << "\"/>\n";
  }
  if (!visual.empty())
    x << "      <geom name=\"" << name << "_visual\" type=\"mesh\" mesh=\"" << name << "\" pos=\""
      << vec(toMjcfFrame(b.visual_offset)) << "\" quat=\"" << quat(kToMjcf * b.visual_rotation)
      << "\" contype=\"0\" conaffinity=\"0\" density=\"0\" group=\"1\" rgba=\"" << rgba(colour, 1.f) << "\"/>\n";
  x << "    </body>\n";
}

}  // namespace

glm::vec3 toMjcfFrame(const glm::vec3& room) { return kToMjcf * room; }
glm::vec3 fromMjcfFrame(const glm::vec3& mjcf) { return glm::transpose(kToMjcf) * mjcf; }
glm::mat3 fromMjcfFrame(const glm::mat3& mjcf_turn) { return glm::transpose(kToMjcf) * mjcf_turn * kToMjcf; }

std::string mjcfText(const PhysicsScene& scene, const PhysicsSettings& s, const std::vector<fs::path>& visuals) {
  VOX_CHECK(visuals.size() == scene.bodies.size());
  const Palette palette = Palette::load();
  // MuJoCo 2.2 preallocates its contacts (a full buffer drops contacts and objects fall
  // through the floor) and constraint rows (4 a contact; memory grows with their square):
  // two contacts a moving box is what settled rooms and shelves use (mujoco_engine.cpp
  // doubles it where not). Static boxes never touch each other: a shelf's thousand
  // board boxes would make the buffers gigabytes that every scene allocates and clears.
  std::size_t boxes = 0;
  for (const PhysicsBody& b : scene.bodies) boxes += b.compound.boxes.size();
  const std::size_t contacts = std::min<std::size_t>(100 + 2 * boxes, kMaxMujocoContacts);
  std::ostringstream x;
  x << "<mujoco model=\"" << markupEscaped(scene.scene_id) << "\">\n"
    << "  <!-- voxscene " << VOXSCENE_VERSION << ": " << markupEscaped(scene.room_type)
    << ". z up: the room frame's (x, y, z) is (x, -z, y) here. Groups: 1 visual meshes, 2 walls, "
       "3 collision boxes. -->\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << s.timestep << "\" gravity=\"0 0 -9.81\"/>\n"
    << "  <size nconmax=\"" << contacts << "\" njmax=\"" << kMujocoRowsPerContact * contacts << "\"/>\n"
    << "  <default><geom friction=\"" << s.friction << " 0.005 0.0001\"/></default>\n"
    << "  <visual><headlight ambient=\"0.4 0.4 0.4\" diffuse=\"0.6 0.6 0.6\"/></visual>\n";
  x << "  <asset>\n";
  for (std::size_t i = 0; i < scene.bodies.size(); ++i)
    if (!visuals[i].empty())
      x << "    <mesh name=\"object_" << scene.bodies[i].index << "\" file=\"" << markupEscaped(visuals[i].string())
        << "\" scale=\"" << vec(scene.bodies[i].visual_scale) << "\"/>\n";
  x << "  </asset>\n  <worldbody>\n";
  x << "    <light name=\"sun\" directional=\"true\" pos=\"0 0 " << 2.f * scene.height << "\" dir=\"0.3 0.2 -1\"/>\n";
  x << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.05\" rgba=\"" << rgba(palette.floor(), 1.f) << "\"/>\n";
  // Each static box its own body welded to the world: MuJoCo 2.2 prunes collisions body
  // by body, and tests every geom of a body against a body it meets, so one world body of
  // hundreds of boards and walls made every step test each of them against each object's
  // boxes.
  for (const StaticBox& st : scene.statics) {
    const bool wall = st.name.rfind("wall_", 0) == 0;
    x << "    <body name=\"" << markupEscaped(st.name) << "\" pos=\"" << vec(toMjcfFrame(st.box.centre)) << "\" quat=\""
      << yawQuat(st.yaw) << "\"><geom name=\"" << markupEscaped(st.name) << "\" type=\"box\" size=\""
      << halfSize(st.box.half) << "\" group=\"" << (wall ? "2" : "0") << "\" rgba=\""
      << (wall ? rgba(palette.structure(), 0.15f) : rgba(palette.structure(), 1.f)) << "\"/></body>\n";
  }
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) writeBody(x, scene.bodies[i], s, visuals[i], palette);
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

fs::path mujocoVisualMesh(const fs::path& raw_obj, const fs::path& mesh_dir) {
  std::error_code ec;
  const auto size = fs::file_size(raw_obj, ec);
  if (ec) throw IoError(raw_obj.string() + ": " + ec.message());
  const auto time = fs::last_write_time(raw_obj).time_since_epoch().count();
  const std::string key =
      sha256Hex(fs::absolute(raw_obj).lexically_normal().string() + "|" + std::to_string(size) + "|" + std::to_string(time))
          .substr(0, 16);
  const fs::path out = mesh_dir / (raw_obj.parent_path().filename().string() + "-" + key + ".obj");
  if (fs::is_regular_file(out)) return out;
  const Mesh mesh = readObj(raw_obj);
  glm::dvec3 centre(0.0);
  for (const auto& v : mesh.vertices) centre += glm::dvec3(v);
  centre /= std::max<std::size_t>(1, mesh.vertices.size());
  std::ostringstream o;
  o << "# " << raw_obj.string() << " as a triangle soup for MuJoCo (voxscene)\n" << std::setprecision(7);
  int n = 0;
  for (const auto& t : mesh.triangles) {
    glm::vec3 a = mesh.vertices[t.x], b = mesh.vertices[t.y], c = mesh.vertices[t.z];
    if (glm::dot(glm::cross(b - a, c - a), glm::vec3(glm::dvec3(a) - centre)) < 0.f) std::swap(b, c);
    for (const glm::vec3& p : {a, b, c}) o << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    o << "f " << n + 1 << ' ' << n + 2 << ' ' << n + 3 << '\n';
    n += 3;
  }
  fs::create_directories(mesh_dir);
  writeFileAtomic(out, o.str());
  return out;
}

fs::path writeSceneMjcf(const fs::path& dir, const PhysicsScene& scene, const PhysicsSettings& settings,
                        const fs::path& mesh_dir) {
  const fs::path meshes = mesh_dir.empty() ? cacheDir() / "mjcf-meshes" : mesh_dir;
  std::vector<fs::path> visuals;
  for (const PhysicsBody& b : scene.bodies)
    visuals.push_back(b.visual_mesh.empty() ? fs::path() : fs::absolute(mujocoVisualMesh(b.visual_mesh, meshes)));
  const fs::path xml = dir / "scene.xml";
  writeFileAtomic(xml, mjcfText(scene, settings, visuals));
  return xml;
}

}  // namespace voxscene
