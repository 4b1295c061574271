#include "voxscene/io/result_folder.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/io/safe_name.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

float requireFloatKey(const Json& obj, const std::string& key, const std::string& where) {
  return requireFiniteFloat(requireKey(obj, key, where), where + "." + key);
}


glm::mat4 matrixFromJson(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 4) throw FormatError(where + ": expected 4 rows of 4 numbers");
  glm::mat4 m(1.f);
  for (int r = 0; r < 4; ++r) {
    const std::string wr = where + "[" + std::to_string(r) + "]";
    if (!j[r].is_array() || j[r].size() != 4) throw FormatError(wr + ": expected a row of 4 numbers");
    // Row-major in the file, column-major in glm: m[col][row].
    for (int c = 0; c < 4; ++c) m[c][r] = requireFiniteFloat(j[r][c], wr + "[" + std::to_string(c) + "]");
  }
  if (m[0][3] != 0.f || m[1][3] != 0.f || m[2][3] != 0.f || m[3][3] != 1.f)
    throw FormatError(where + "[3]: the last row must be [0, 0, 0, 1]");
  return m;
}

Polygon2 floorFromJson(const Json& j, const std::string& where) {
  if (!j.is_array()) throw FormatError(where + ": expected a list of [x, z] pairs");
  Polygon2 poly;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string wi = where + "[" + std::to_string(i) + "]";
    if (!j[i].is_array() || j[i].size() != 2) throw FormatError(wi + ": expected [x, z], got " + j[i].dump());
    poly.emplace_back(requireFiniteFloat(j[i][0], wi + "[0]"), requireFiniteFloat(j[i][1], wi + "[1]"));
  }
  return poly;
}

void validateFloor(const Polygon2& floor, const std::string& room_type, const std::string& where) {
  if (floor.empty() && room_type == "shelf") return;
  if (floor.size() < 3)
    throw FormatError(where + ": a floor needs at least 3 vertices, got " + std::to_string(floor.size()));
  if (floor.size() > kMaxFloorVertices)
    throw FormatError(where + ": " + std::to_string(floor.size()) + " vertices, more than the " +
                      std::to_string(kMaxFloorVertices) + " a room floor may have");
  if (!isSimplePolygon(floor)) throw FormatError(where + ": the floor polygon is not simple");
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void validateBox(const Box& b, const std::string& where) {
  if (!finite(b.position) || !finite(b.size) || !std::isfinite(b.angle))
    throw FormatError(where + ": value is not finite");
  if (b.size.x < 0.f || b.size.y < 0.f || b.size.z < 0.f)
    throw FormatError(where + ".size: half extents must not be negative");
}

// The checks of reading, applied to an in-memory scene before writing it.
void validateScene(const ResultScene& s, const std::string& origin) {
  if (!isRoomType(s.room_type)) throw FormatError(origin + ": room_type: unknown room type '" + s.room_type + "'");
  if (!(s.voxel_size > 0.f) || !std::isfinite(s.voxel_size))
    throw FormatError(origin + ": voxel_size: must be a positive number");
  if (!(s.height > 0.f) || !std::isfinite(s.height)) throw FormatError(origin + ": height: must be a positive number");
  validateFloor(s.floor, s.room_type, origin + ": floor");
  for (std::size_t i = 0; i < s.structure.size(); ++i)
    validateBox(s.structure[i].box, origin + ": structure[" + std::to_string(i) + "]");
  std::set<int> seen;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const ResultObject& o = s.objects[i];
    const std::string w = origin + ": objects[" + std::to_string(i) + "]";
    if (o.index < 0) throw FormatError(w + ".index: must not be negative");
    if (!seen.insert(o.index).second) throw FormatError(w + ".index: index " + std::to_string(o.index) + " repeated");
    if (o.category.empty()) throw FormatError(w + ".category: empty");
    validateBox(o.anchor, w + ".anchor");
    if (o.anchor_inside) validateBox(*o.anchor_inside, w + ".anchor_inside");
    if (o.box) validateBox(*o.box, w + ".box");
    if (o.status != ResultStatus::kPlaced && o.reason.empty())
      throw FormatError(w + ".reason: required where status is '" + toString(o.status) + "'");
    if (o.asset.has_value() != o.matrix.has_value())
      throw FormatError(w + (o.asset ? ".matrix: missing (an asset comes with its matrix)"
                                     : ".asset: missing (a matrix comes with its asset)"));
    if (o.asset && o.asset->path.empty()) throw FormatError(w + ".asset.path: empty");
    if (o.matrix) {
      const glm::mat4& m = *o.matrix;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          if (!std::isfinite(m[c][r])) throw FormatError(w + ".matrix: value is not finite");
      if (m[0][3] != 0.f || m[1][3] != 0.f || m[2][3] != 0.f || m[3][3] != 1.f)
        throw FormatError(w + ".matrix[3]: the last row must be [0, 0, 0, 1]");
    }
  }
}

}  // namespace

Json matrixToJson(const glm::mat4& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
  return rows;
}

// {position, size, angle}; sizes are half extents and must not be negative.
Box boxFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw FormatError(where + ": expected an object, got " + j.dump());
  Box b;
  b.position = requireVec3(requireKey(j, "position", where), where + ".position");
  b.size = requireVec3(requireKey(j, "size", where), where + ".size");
  b.angle = requireFloatKey(j, "angle", where);
  if (b.size.x < 0.f || b.size.y < 0.f || b.size.z < 0.f)
    throw FormatError(where + ".size: half extents must not be negative");
  return b;
}

Json boxToJson(const Box& b) {
  return {{"position", {b.position.x, b.position.y, b.position.z}},
          {"size", {b.size.x, b.size.y, b.size.z}},
          {"angle", b.angle}};
}

const char* toString(ResultStatus s) {
  switch (s) {
    case ResultStatus::kPlaced: return "placed";
    case ResultStatus::kEmpty: return "empty";
    case ResultStatus::kRejected: return "rejected";
  }
  return "?";
}

std::optional<ResultStatus> parseResultStatus(const std::string& s) {
  if (s == "placed") return ResultStatus::kPlaced;
  if (s == "empty") return ResultStatus::kEmpty;
  if (s == "rejected") return ResultStatus::kRejected;
  return std::nullopt;
}

ResultScene resultSceneFromJson(const Json& j, const std::string& origin) {
  if (!j.is_object()) throw FormatError(origin + ": expected a JSON object");
  const std::string o = origin + ": ";
  const std::string format = requireString(j, "format", origin);
  if (format != kResultFormat)
    throw FormatError(o + "format: expected '" + std::string(kResultFormat) + "', got '" + format + "'");
  const Json& ver = requireKey(j, "version", origin);
  if (!ver.is_number_integer() || ver.get<int>() != kResultVersion)
    throw FormatError(o + "version: expected " + std::to_string(kResultVersion) + ", got " + ver.dump());

  ResultScene s;
  if (j.contains("provenance")) {
    if (!j["provenance"].is_object()) throw FormatError(o + "provenance: expected an object");
    s.provenance = j["provenance"];
  }
  s.scene_id = requireString(j, "scene_id", origin);
  requireSafeName(s.scene_id, origin + ": scene_id");  // later stages name files by it
  s.room_type = requireString(j, "room_type", origin);
  if (!isRoomType(s.room_type)) throw FormatError(o + "room_type: unknown room type '" + s.room_type + "'");
  s.voxel_size = requireFloatKey(j, "voxel_size", origin);
  s.height = requireFloatKey(j, "height", origin);
  s.floor = floorFromJson(requireKey(j, "floor", origin), o + "floor");

  const Json& st = requireKey(j, "structure", origin);
  if (!st.is_array()) throw FormatError(o + "structure: expected a list");
  for (std::size_t i = 0; i < st.size(); ++i) {
    const std::string w = o + "structure[" + std::to_string(i) + "]";
    ResultStructure rs;
    rs.box = boxFromJson(st[i], w);
    rs.box.category = requireString(st[i], "category", w);
    if (st[i].contains("mesh")) rs.mesh = requireString(st[i], "mesh", w);
    s.structure.push_back(std::move(rs));
  }

  const Json& objs = requireKey(j, "objects", origin);
  if (!objs.is_array()) throw FormatError(o + "objects: expected a list");
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const Json& jo = objs[i];
    const std::string w = o + "objects[" + std::to_string(i) + "]";
    if (!jo.is_object()) throw FormatError(w + ": expected an object");
    ResultObject r;
    const Json& idx = requireKey(jo, "index", w);
    if (!idx.is_number_integer()) throw FormatError(w + ".index: expected an integer, got " + idx.dump());
    r.index = idx.get<int>();
    r.category = requireString(jo, "category", w);
    r.anchor = boxFromJson(requireKey(jo, "anchor", w), w + ".anchor");
    if (jo.contains("anchor_inside") && !jo["anchor_inside"].is_null())
      r.anchor_inside = boxFromJson(jo["anchor_inside"], w + ".anchor_inside");
    const std::string status = requireString(jo, "status", w);
    const auto ps = parseResultStatus(status);
    if (!ps) throw FormatError(w + ".status: expected placed|empty|rejected, got '" + status + "'");
    r.status = *ps;
    if (jo.contains("reason") && !jo["reason"].is_null()) r.reason = requireString(jo, "reason", w);
    if (jo.contains("voxels") && !jo["voxels"].is_null()) {
      const Json& v = jo["voxels"];
      if (!v.is_number_integer() || v.get<long long>() < 0)
        throw FormatError(w + ".voxels: expected a non-negative integer, got " + v.dump());
      r.voxels = v.get<std::size_t>();
    }
    if (jo.contains("box") && !jo["box"].is_null()) r.box = boxFromJson(jo["box"], w + ".box");
    if (jo.contains("asset") && !jo["asset"].is_null()) {
      const Json& ja = jo["asset"];
      const std::string wa = w + ".asset";
      if (!ja.is_object()) throw FormatError(wa + ": expected an object");
      ResultAsset a;
      a.model_id = requireString(ja, "model_id", wa);
      a.path = requireString(ja, "path", wa);
      if (ja.contains("score") && !ja["score"].is_null()) a.score = requireFloatKey(ja, "score", wa);
      r.asset = std::move(a);
    }
    if (jo.contains("matrix") && !jo["matrix"].is_null()) r.matrix = matrixFromJson(jo["matrix"], w + ".matrix");
    s.objects.push_back(std::move(r));
  }
  validateScene(s, origin);
  return s;
}

Json resultSceneToJson(const ResultScene& s) {
  Json floor = Json::array();
  for (const auto& p : s.floor) floor.push_back({p.x, p.y});
  Json structure = Json::array();
  for (const auto& st : s.structure) {
    Json js = boxToJson(st.box);
    js["category"] = st.box.category;
    if (!st.mesh.empty()) js["mesh"] = st.mesh;
    structure.push_back(std::move(js));
  }
  Json objects = Json::array();
  for (const auto& o : s.objects) {
    Json jo = {{"index", o.index}, {"category", o.category}, {"anchor", boxToJson(o.anchor)},
               {"status", toString(o.status)}};
    if (o.anchor_inside) jo["anchor_inside"] = boxToJson(*o.anchor_inside);
    if (!o.reason.empty()) jo["reason"] = o.reason;
    if (o.voxels) jo["voxels"] = *o.voxels;
    if (o.box) jo["box"] = boxToJson(*o.box);
    if (o.asset) {
      Json ja = {{"model_id", o.asset->model_id}, {"path", o.asset->path}};
      if (o.asset->score) ja["score"] = *o.asset->score;
      jo["asset"] = std::move(ja);
    }
    if (o.matrix) jo["matrix"] = matrixToJson(*o.matrix);
    objects.push_back(std::move(jo));
  }
  Json j = {{"format", kResultFormat}, {"version", kResultVersion}, {"scene_id", s.scene_id},
            {"room_type", s.room_type}, {"voxel_size", s.voxel_size}, {"floor", floor},
            {"height", s.height},       {"structure", structure},     {"objects", objects}};
  if (!s.provenance.is_null()) j["provenance"] = s.provenance;
  return j;
}

static fs::path objectsJsonPath(const fs::path& path) {
  return fs::is_directory(path) ? path / "objects.json" : path;
}

ResultScene readResultObjects(const fs::path& path) {
  const fs::path file = objectsJsonPath(path);
  return resultSceneFromJson(readJsonFile(file), file.string());
}

void writeResultObjects(const fs::path& path, const ResultScene& scene) {
  const fs::path file = objectsJsonPath(path);
  validateScene(scene, file.string());
  writeJsonFileAtomic(file, resultSceneToJson(scene));
}

fs::path resolveResultPath(const fs::path& objects_json, const std::string& p) {
  const fs::path q(p);
  if (q.is_absolute()) return q;
  return objectsJsonPath(objects_json).parent_path() / q;
}

glm::mat4 boxFitMatrix(const Aabb& raw, const Box& box) {
  const glm::vec3 half = 0.5f * raw.extent();
  glm::vec3 scale(1.f);
  for (int a = 0; a < 3; ++a)
    if (half[a] > 1e-9f) scale[a] = box.size[a] / half[a];
  const glm::mat3 r = yawMatrix(box.angle);
  glm::mat4 m(1.f);
  for (int c = 0; c < 3; ++c)
    for (int rr = 0; rr < 3; ++rr) m[c][rr] = r[c][rr] * scale[c];
  const glm::vec3 centre = raw.empty() ? glm::vec3(0.f) : raw.centre();
  const glm::vec3 t = box.position - glm::mat3(m) * centre;
  m[3] = glm::vec4(t, 1.f);
  return m;
}

namespace {

void collectResultFolders(const fs::path& dir, int depth, std::vector<fs::path>& out) {
  std::error_code ec;
  if (fs::is_regular_file(dir / "objects.json", ec)) {
    out.push_back(dir);
    return;
  }
  if (depth == 0 || !fs::is_directory(dir, ec)) return;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec)) collectResultFolders(e.path(), depth - 1, out);
}

}  // namespace

std::vector<fs::path> findResultFolders(const fs::path& root, int depth) {
  std::vector<fs::path> out;
  collectResultFolders(root, depth, out);
  if (out.empty())
    throw IoError(root.string() + ": no result folder (objects.json) here or up to " + std::to_string(depth) +
                  " levels below");
  std::sort(out.begin(), out.end());
  return out;
}

bool isResultFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && (fs::exists(dir / "objects.json", ec) || fs::exists(dir / "layout.vdb", ec) ||
                                       fs::exists(dir / "manifest.json", ec));
}

ResultFolderCheck inspectResultFolder(const fs::path& dir, const std::string& scene_id,
                                      const std::vector<std::string>& stages) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return {};
  if (!fs::is_directory(dir, ec)) return {ResultFolderState::kForeign, "is a file, not a result folder"};
  if (!isResultFolder(dir))
    return {ResultFolderState::kForeign, "is a folder that holds no objects.json or layout.vdb (not a result folder)"};
  const ManifestCheck m = verifyResultManifest(dir);
  if (!m.ok) return {ResultFolderState::kBroken, m.detail};
  for (const auto& s : stages)
    if (std::find(m.stages.begin(), m.stages.end(), s) == m.stages.end())
      return {ResultFolderState::kBroken, "stage '" + s + "' was not done"};
  try {
    const ResultScene r = readResultObjects(dir / "objects.json");
    if (r.scene_id != scene_id)
      return {ResultFolderState::kBroken, "objects.json is of scene '" + r.scene_id + "', not '" + scene_id + "'"};
  } catch (const Error& e) {
    return {ResultFolderState::kBroken, e.what()};
  }
  return {ResultFolderState::kComplete, ""};
}

}  // namespace voxscene
