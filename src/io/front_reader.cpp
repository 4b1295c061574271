#include "voxscene/io/front_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "voxscene/error.h"
#include "voxscene/geometry/box.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"

namespace voxscene {
namespace fs = std::filesystem;

const char* toString(FrontSkipReason r) {
  switch (r) {
    case FrontSkipReason::kInvalid: return "invalid";
    case FrontSkipReason::kMissingJid: return "missing_jid";
    case FrontSkipReason::kUnknownCategory: return "unknown_category";
    case FrontSkipReason::kMeshUnreadable: return "mesh_unreadable";
    case FrontSkipReason::kUnresolvedRef: return "unresolved_ref";
  }
  return "?";
}

int FrontReadReport::count(FrontSkipReason r) const {
  return static_cast<int>(std::count_if(skipped.begin(), skipped.end(),
                                        [r](const FrontSkip& s) { return s.reason == r; }));
}

std::string FrontReadReport::toString() const {
  std::ostringstream o;
  int objects = 0;
  for (const auto& r : rooms) objects += r.objects;
  o << houses << " houses, " << rooms_seen << " rooms seen, " << rooms.size() << " selected, "
    << rooms_without_floor.size() << " dropped without floor, " << objects << " objects, "
    << skipped.size() << " children skipped (";
  const FrontSkipReason all[] = {FrontSkipReason::kInvalid, FrontSkipReason::kMissingJid,
                                 FrontSkipReason::kUnknownCategory, FrontSkipReason::kMeshUnreadable,
                                 FrontSkipReason::kUnresolvedRef};
  for (std::size_t i = 0; i < std::size(all); ++i)
    o << (i ? ", " : "") << voxscene::toString(all[i]) << " " << count(all[i]);
  o << ")\n";
  for (const auto& r : rooms)
    o << "  " << r.scene_id << " (" << r.raw_type << "): " << r.objects << " objects, " << r.skipped
      << " skipped\n";
  return o.str();
}

namespace {

// ---------------------------------------------------------------------------------
// JSON access. Python's json writes NaN/Infinity bare, which is not JSON: such tokens
// become strings first so the number readers can name the field that holds them.

std::string quoteNonFiniteTokens(const std::string& text) {
  if (text.find("NaN") == std::string::npos && text.find("Infinity") == std::string::npos) return text;
  std::string out;
  out.reserve(text.size() + 64);
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    bool replaced = false;
    for (const char* tok : {"-Infinity", "Infinity", "NaN"}) {
      const std::size_t n = std::char_traits<char>::length(tok);
      if (text.compare(i, n, tok) == 0) {
        out += '"';
        out += tok;
        out += '"';
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return out;
}

bool isNonFiniteToken(const Json& v) {
  if (!v.is_string()) return false;
  const auto& s = v.get_ref<const std::string&>();
  return s == "NaN" || s == "Infinity" || s == "-Infinity";
}

float finiteNumber(const Json& v, const std::string& where) {
  if (isNonFiniteToken(v))
    throw FormatError(where + ": value is not finite (" + v.get<std::string>() + ")");
  if (!v.is_number()) throw FormatError(where + ": expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > 3.0e38) throw FormatError(where + ": value is not finite");
  return static_cast<float>(d);
}

template <int N>
glm::vec<N, float> finiteVec(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != N)
    throw FormatError(where + ": expected " + std::to_string(N) + " numbers, got " + v.dump());
  glm::vec<N, float> out;
  for (int i = 0; i < N; ++i) out[i] = finiteNumber(v[i], where + "[" + std::to_string(i) + "]");
  return out;
}

const Json* findKey(const Json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

std::optional<std::string> optionalString(const Json& obj, const char* key) {
  const Json* v = findKey(obj, key);
  if (!v || !v->is_string()) return std::nullopt;
  return v->get<std::string>();
}

// ---------------------------------------------------------------------------------
// Architecture meshes: flat xyz (house frame) and flat 0-based triangle faces.

struct ArchMesh {
  std::string type;
  std::vector<glm::vec3> xyz;
  std::vector<glm::ivec3> faces;
};

ArchMesh parseArchMesh(const Json& m, const std::string& where) {
  ArchMesh out;
  out.type = optionalString(m, "type").value_or("");
  const Json& xyz = requireKey(m, "xyz", where);
  if (!xyz.is_array() || xyz.size() % 3 != 0)
    throw FormatError(where + ".xyz: expected a flat list of 3 numbers a vertex");
  out.xyz.resize(xyz.size() / 3);
  for (std::size_t i = 0; i < xyz.size(); ++i)
    out.xyz[i / 3][static_cast<int>(i % 3)] = finiteNumber(xyz[i], where + ".xyz[" + std::to_string(i) + "]");
  const Json& faces = requireKey(m, "faces", where);
  if (!faces.is_array() || faces.size() % 3 != 0)
    throw FormatError(where + ".faces: expected a flat list of 3 indices a triangle");
  out.faces.resize(faces.size() / 3);
  const auto nv = static_cast<std::int64_t>(out.xyz.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Json& f = faces[i];
    if (!f.is_number_integer() || f.get<std::int64_t>() < 0 || f.get<std::int64_t>() >= nv)
      throw FormatError(where + ".faces[" + std::to_string(i) + "]: expected a vertex index in [0, " +
                        std::to_string(nv) + "), got " + f.dump());
    out.faces[i / 3][static_cast<int>(i % 3)] = static_cast<int>(f.get<std::int64_t>());
  }
  return out;
}

// The floor outline (house frame, x–z): the largest boundary loop of all floor triangles.
std::vector<glm::dvec2> floorOutline(const std::vector<const ArchMesh*>& floors) {
  std::vector<glm::dvec2> points;
  std::vector<glm::ivec3> tris;
  for (const ArchMesh* m : floors) {
    const int base = static_cast<int>(points.size());
    for (const auto& v : m->xyz) points.emplace_back(v.x, v.z);
    for (const auto& f : m->faces) tris.emplace_back(base + f.x, base + f.y, base + f.z);
  }
  return largestBoundaryLoop(points, tris);
}

// ---------------------------------------------------------------------------------

// In shelf scenes the shelf body is fixed geometry (docs/formats.md §3: largeshelf is structure).
bool isStructureClass(const std::string& room_type, const std::string& cls) {
  return room_type == "shelf" && cls == "largeshelf";
}

struct Placement {
  glm::vec3 pos{0.f}, scale{1.f};
  glm::quat rot{1.f, 0.f, 0.f, 0.f};
};

Placement parsePlacement(const Json& child, const std::string& where) {
  Placement pl;
  pl.pos = finiteVec<3>(requireKey(child, "pos", where), where + ".pos");
  const glm::vec4 q = finiteVec<4>(requireKey(child, "rot", where), where + ".rot");
  pl.scale = finiteVec<3>(requireKey(child, "scale", where), where + ".scale");
  const float norm = glm::length(q);
  if (!(norm > 1e-6f)) throw FormatError(where + ".rot: zero quaternion");
  pl.rot = glm::quat(q.w / norm, q.x / norm, q.y / norm, q.z / norm);  // file order x,y,z,w
  return pl;
}

// One house JSON read into the rooms of one type: the architecture meshes give each
// room its frame (floor outline, centroid, height), its furniture children become
// objects (or structure).
class HouseReader {
 public:
  HouseReader(const fs::path& path, const Json& j, const FutureDatabase& db, const ClassTable& table,
              const FrontReadOptions& opt, FrontReadReport& report)
      : file_(path.string()), j_(j), db_(db), table_(table), opt_(opt), report_(report) {
    if (!j.is_object()) throw FormatError(file_ + ": expected a JSON object (a 3D-FRONT house)");
    house_id_ = optionalString(j, "uid").value_or(path.stem().string());
    furniture_idx_ = indexByUid("furniture");
    mesh_idx_ = indexByUid("mesh");
  }

  std::vector<RoomScene> rooms() {
    const Json& scene = requireKey(j_, "scene", file_);
    const Json& rooms = requireKey(scene, "room", file_ + ": scene");
    if (!rooms.is_array()) throw FormatError(file_ + ": scene.room: expected a list");
    std::vector<RoomScene> result;
    for (std::size_t r = 0; r < rooms.size(); ++r) {
      const std::string rpath = "scene.room[" + std::to_string(r) + "]";
      const Json& room = rooms[r];
      if (!room.is_object()) throw FormatError(file_ + ": " + rpath + ": expected an object");
      ++report_.rooms_seen;
      const std::string raw_type = optionalString(room, "type").value_or("");
      if (!roomTypeMatches(raw_type, opt_.room_type)) continue;
      RoomScene rs;
      rs.room_type = opt_.room_type;
      rs.raw_type = raw_type;
      rs.scene_id = house_id_ + "_" + optionalString(room, "instanceid").value_or("room" + std::to_string(r));
      const Json* children = findKey(room, "children");
      if (children && !children->is_array()) throw FormatError(file_ + ": " + rpath + ".children: expected a list");
      static const Json kNone = Json::array();
      if (!roomFrame(children ? *children : kNone, rpath, rs)) {
        report_.rooms_without_floor.push_back(rs.scene_id);
        continue;
      }
      FrontRoomCount counts{rs.scene_id, raw_type, 0, 0};
      if (children)
        for (std::size_t c = 0; c < children->size(); ++c)
          furniture((*children)[c], rpath + ".children[" + std::to_string(c) + "]", rs, counts);
      report_.rooms.push_back(counts);
      result.push_back(std::move(rs));
    }
    return result;
  }

 private:
  // uid -> index for furniture and architecture meshes.
  std::unordered_map<std::string, std::size_t> indexByUid(const char* key) const {
    std::unordered_map<std::string, std::size_t> idx;
    const Json* list = findKey(j_, key);
    if (!list) return idx;
    if (!list->is_array()) throw FormatError(file_ + ": " + key + ": expected a list");
    for (std::size_t i = 0; i < list->size(); ++i)
      if (auto uid = optionalString((*list)[i], "uid")) idx.emplace(*uid, i);
    return idx;
  }

  const ArchMesh& archMesh(std::size_t i) {  // parsed on first reference
    auto it = meshes_.find(i);
    if (it != meshes_.end()) return it->second;
    return meshes_.emplace(i, parseArchMesh(j_["mesh"][i], file_ + ": mesh[" + std::to_string(i) + "]"))
        .first->second;
  }

  // The room's frame from its architecture children: the floor outline about the floor's
  // centroid and the height. False where it has no floor; FormatError where the outline
  // is not a simple polygon.
  bool roomFrame(const Json& children, const std::string& rpath, RoomScene& rs) {
    std::vector<const ArchMesh*> floors;
    float height = -std::numeric_limits<float>::max();
    for (const Json& child : children) {
      const auto ref = optionalString(child, "ref");
      if (!ref) continue;
      auto it = mesh_idx_.find(*ref);
      if (it == mesh_idx_.end()) continue;
      const ArchMesh& m = archMesh(it->second);
      if (m.type == "Floor") floors.push_back(&m);
      if (m.type == "Ceiling" || m.type == "WallInner" || m.type == "WallOuter")
        for (const auto& v : m.xyz) height = std::max(height, v.y);
    }
    Aabb floor_box;
    for (const ArchMesh* m : floors)
      for (const auto& v : m->xyz) floor_box.add(v);
    if (floor_box.empty()) return false;
    const glm::vec3 centroid(floor_box.centre().x, 0.f, floor_box.centre().z);
    rs.floor_centroid = centroid;
    rs.height = height > 0.f ? height : opt_.default_height;
    for (const auto& q : floorOutline(floors))
      rs.floor.emplace_back(static_cast<float>(q.x - centroid.x), static_cast<float>(q.y - centroid.z));
    // The loop may pass a vertex twice (folded or overlapping triangles), which the
    // edge-crossing test alone does not see.
    Polygon2 sorted = rs.floor;
    std::sort(sorted.begin(), sorted.end(),
              [](const glm::vec2& a, const glm::vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    const bool repeats = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
    if (rs.floor.size() < 3 || repeats || !isSimplePolygon(rs.floor))
      throw FormatError(file_ + ": house " + house_id_ + ", room " + rpath + " (" + rs.scene_id +
                        "): the floor outline is not a simple polygon (" + std::to_string(rs.floor.size()) +
                        " vertices)");
    return true;
  }

  // One child of a room: a furniture piece of a class becomes an object (or structure)
  // of `rs`; anything that is not is skipped with its reason (architecture silently).
  void furniture(const Json& child, const std::string& cpath, RoomScene& rs, FrontRoomCount& counts) {
    auto skip = [&](FrontSkipReason why, const std::string& ref, const std::string& jid, const std::string& detail) {
      report_.skipped.push_back({rs.scene_id, cpath, ref, jid, why, detail});
      ++counts.skipped;
    };
    const auto ref = optionalString(child, "ref");
    if (!ref) return skip(FrontSkipReason::kUnresolvedRef, "", "", "no ref");
    if (mesh_idx_.count(*ref)) return;
    auto fit = furniture_idx_.find(*ref);
    if (fit == furniture_idx_.end()) return skip(FrontSkipReason::kUnresolvedRef, *ref, "", "not a furniture or mesh uid");
    const Placement pl = parsePlacement(child, file_ + ": " + cpath);
    const Json& f = j_["furniture"][fit->second];
    const Json* valid = findKey(f, "valid");
    const auto jid = optionalString(f, "jid");
    if (!valid || !valid->is_boolean() || !valid->get<bool>() || !jid || jid->empty())
      return skip(FrontSkipReason::kInvalid, *ref, jid.value_or(""),
                  !jid ? "no jid" : (valid ? "valid: " + valid->dump() : "no valid flag"));
    const FutureModel* model = db_.find(*jid);
    if (!model) return skip(FrontSkipReason::kMissingJid, *ref, *jid, "not in " + db_.root().string());
    const auto cls = table_.classOf(model->category);
    if (!cls) return skip(FrontSkipReason::kUnknownCategory, *ref, *jid, model->category);

    SceneObject obj;
    Aabb raw;
    try {
      if (opt_.load_meshes) {
        obj.mesh = db_.loadMesh(*jid);
        raw = obj.mesh->bounds();
      } else {
        raw = db_.modelBounds(*jid);
      }
    } catch (const Error& e) {
      return skip(FrontSkipReason::kMeshUnreadable, *ref, *jid, e.what());
    }
    if (raw.empty()) return skip(FrontSkipReason::kMeshUnreadable, *ref, *jid, "no vertex");
    obj.category = *cls;
    obj.model_id = *jid;
    obj.mesh_path = model->obj_path.string();
    obj.instance_id = optionalString(child, "instanceid").value_or(*ref);
    const glm::mat4 rot = glm::mat4_cast(pl.rot);
    obj.transform =
        glm::translate(glm::mat4(1.f), pl.pos - rs.floor_centroid) * rot * glm::scale(glm::mat4(1.f), pl.scale);
    obj.box.position = glm::vec3(obj.transform * glm::vec4(raw.centre(), 1.f));
    obj.box.size = 0.5f * raw.extent() * glm::abs(pl.scale);
    obj.box.angle = yawFromMatrix(glm::mat3(rot));
    obj.box.category = *cls;
    if (isStructureClass(opt_.room_type, *cls)) {
      rs.structure.push_back(std::move(obj));
      return;
    }
    rs.objects.push_back(std::move(obj));
    ++counts.objects;
  }

  const std::string file_;
  const Json& j_;
  const FutureDatabase& db_;
  const ClassTable& table_;
  const FrontReadOptions& opt_;
  FrontReadReport& report_;
  std::string house_id_;
  std::unordered_map<std::string, std::size_t> furniture_idx_, mesh_idx_;
  std::unordered_map<std::size_t, ArchMesh> meshes_;
};

std::vector<RoomScene> readHouse(const fs::path& path, const Json& j, const FutureDatabase& db,
                                 const ClassTable& table, const FrontReadOptions& opt, FrontReadReport& report) {
  return HouseReader(path, j, db, table, opt, report).rooms();
}

}  // namespace

std::vector<RoomScene> readFrontHouse(const fs::path& house_json, const FutureDatabase& db,
                                      const ClassTable& table, const FrontReadOptions& opt,
                                      FrontReadReport* report) {
  if (!isRoomType(opt.room_type))
    throw ConfigError("3D-FRONT reader: room type '" + opt.room_type +
                      "' is not one of bedroom, livingroom, diningroom, library, shelf");
  if (table.roomType() != opt.room_type)
    throw ConfigError("3D-FRONT reader: class table of room type '" + table.roomType() +
                      "' given for room type '" + opt.room_type + "'");
  std::error_code ec;
  if (!fs::is_regular_file(house_json, ec)) throw IoError("3D-FRONT house not found: " + house_json.string());
  const std::string file = house_json.string();
  try {
    const Json j = parseJson(quoteNonFiniteTokens(readFileBytes(house_json)), file);
    // Into a fresh report, merged only on success, so a failed house leaves no trace.
    FrontReadReport rep;
    auto rooms = readHouse(house_json, j, db, table, opt, rep);
    if (report) {
      ++report->houses;
      report->rooms_seen += rep.rooms_seen;
      report->rooms.insert(report->rooms.end(), rep.rooms.begin(), rep.rooms.end());
      report->skipped.insert(report->skipped.end(), rep.skipped.begin(), rep.skipped.end());
      report->rooms_without_floor.insert(report->rooms_without_floor.end(),
                                         rep.rooms_without_floor.begin(), rep.rooms_without_floor.end());
    }
    return rooms;
  } catch (const Json::exception& e) {
    // Anything the checks above missed (a wrong type deep inside, a number overflow).
    throw FormatError(file + ": " + e.what());
  }
}

std::vector<fs::path> listFrontHouses(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {path};
  if (!fs::is_directory(path, ec)) throw IoError("3D-FRONT input not found: " + path.string());
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(path, ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".json") out.push_back(e.path());
  if (ec) throw IoError("cannot list " + path.string() + ": " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace voxscene
