#include "voxscene/io/anchors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/util/limits.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

// Numbers in messages: 2e+06, 0.25, 1e-30 (std::to_string prints 2000000.000000).
std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double round6(float v) { return std::round(static_cast<double>(v) * 1e6) / 1e6; }

Json vec3Json(const glm::vec3& v) { return Json::array({round6(v.x), round6(v.y), round6(v.z)}); }

float number(const Json& v, const std::string& where) {
  if (!v.is_number()) throw FormatError(where + ": expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > 3.0e38) throw FormatError(where + ": value is not finite");
  return static_cast<float>(d);
}

glm::vec3 vec3(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3) throw FormatError(where + ": expected 3 numbers, got " + v.dump());
  return {number(v[0], where + "[0]"), number(v[1], where + "[1]"), number(v[2], where + "[2]")};
}

// The box of an object or structure entry: position, size, and angle or heading.
Box parseBox(const Json& e, const std::string& where) {
  if (!e.is_object()) throw FormatError(where + ": expected an object");
  Box b;
  b.category = requireNonEmptyString(e, "category", where);
  b.position = vec3(requireKey(e, "position", where), where + ".position");
  b.size = vec3(requireKey(e, "size", where), where + ".size");
  if (e.contains("angle")) {
    b.angle = wrapAngle(number(e["angle"], where + ".angle"));
  } else if (e.contains("heading")) {
    const Json& h = e["heading"];
    if (!h.is_array() || h.size() != 2) throw FormatError(where + ".heading: expected [cos, sin], got " + h.dump());
    const float c = number(h[0], where + ".heading[0]"), s = number(h[1], where + ".heading[1]");
    if (!(std::hypot(c, s) > 1e-6f)) throw FormatError(where + ".heading: zero vector");
    b.angle = wrapAngle(std::atan2(s, c));
  } else {
    throw FormatError(where + ": missing key 'angle' (or 'heading')");
  }
  return b;
}

void checkBox(const Box& b, const std::string& where) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(b.position[i]))
      throw FormatError(where + ": position[" + std::to_string(i) + "] is not finite");
    if (!std::isfinite(b.size[i]) || !(b.size[i] > 0.f))
      throw FormatError(where + ": size[" + std::to_string(i) + "] must be a positive half extent, got " +
                        shown(b.size[i]));
  }
  if (!std::isfinite(b.angle)) throw FormatError(where + ": angle is not finite");
}

Json boxJson(const Box& b) {
  return Json{{"category", b.category},
              {"position", vec3Json(b.position)},
              {"size", vec3Json(b.size)},
              {"angle", round6(wrapAngle(b.angle))}};
}

}  // namespace

void validateAnchorScene(const AnchorScene& s, const std::vector<std::string>* vocabulary, const std::string& origin) {
  const std::string where = origin + ": scene '" + s.scene_id + "'";
  if (s.scene_id.empty()) throw FormatError(origin + ": a scene without scene_id");
  requireSafeName(s.scene_id, origin + ": scene_id");  // it names the scene's result folder
  const float max_extent = resourceLimits().max_extent;
  auto tooFar = [&](float v) { return !(std::abs(v) <= max_extent); };
  const std::string limit_hint = " (more than max_extent " + shown(max_extent) + " m)";
  const std::size_t max_objects = resourceLimits().max_objects;
  if (s.objects.size() > max_objects || s.structure.size() > max_objects)
    throw LimitError(where + ": " + std::to_string(std::max(s.objects.size(), s.structure.size())) +
                     " objects, more than the " + std::to_string(max_objects) + " a scene may have (--max-objects)");
  if (!isRoomType(s.room_type))
    throw FormatError(where + ": room_type '" + s.room_type +
                      "' is not one of bedroom, livingroom, diningroom, library, shelf");
  if (!std::isfinite(s.height) || !(s.height > 0.f))
    throw FormatError(where + ": height must be positive, got " + shown(s.height));
  if (tooFar(s.height)) throw LimitError(where + ": height " + shown(s.height) + " m is implausible" + limit_hint);
  for (std::size_t i = 0; i < s.floor.size(); ++i)
    if (!std::isfinite(s.floor[i].x) || !std::isfinite(s.floor[i].y))
      throw FormatError(where + ": floor[" + std::to_string(i) + "] is not finite");
  if (s.floor.empty() && s.room_type != "shelf")
    throw FormatError(where + ": floor is empty (a " + s.room_type +
                      " needs a floor polygon of at least 3 points; for a planner's file that has none, give a "
                      "floor per scene (floors) or the room's floor (floor, e.g. a room size))");
  if (s.floor.size() > kMaxFloorVertices)
    throw FormatError(where + ": floor has " + std::to_string(s.floor.size()) + " vertices, more than the " +
                      std::to_string(kMaxFloorVertices) + " a room floor may have");
  if (!s.floor.empty() && (s.floor.size() < 3 || !isSimplePolygon(s.floor)))
    throw FormatError(where + ": floor is not a simple polygon (" + std::to_string(s.floor.size()) + " vertices)");
  glm::vec2 centre(0.f);  // objects may stand outside the floor (planners err), not arbitrarily far
  if (!s.floor.empty()) {
    if (!(std::abs(signedArea(s.floor)) >= 0.01))
      throw FormatError(where + ": floor has no area (" + std::to_string(s.floor.size()) +
                        " vertices on a line or a point)");
    const PolygonBounds fb = polygonBounds(s.floor);
    const glm::vec2 span = fb.extent();
    if (tooFar(span.x) || tooFar(span.y))
      throw LimitError(where + ": floor spans " + shown(span.x) + " x " + shown(span.y) + " m, an implausible room" +
                       limit_hint);
    centre = 0.5f * (fb.lo + fb.hi);
  }
  auto checkPlausible = [&](const Box& b, const std::string& w) {
    for (int k = 0; k < 3; ++k) {
      if (tooFar(2.f * b.size[k]))
        throw LimitError(w + ": size[" + std::to_string(k) + "] = " + shown(b.size[k]) +
                         " m (half extent) is implausible" + limit_hint);
      if (!(b.size[k] >= 1e-4f))
        throw FormatError(w + ": size[" + std::to_string(k) + "] = " + shown(b.size[k]) +
                          " m (half extent) is below 0.1 mm: wrong units?");
    }
    const glm::vec2 d = glm::vec2(b.position.x, b.position.z) - centre;
    const float distance = glm::length(glm::vec3(d.x, b.position.y, d.y));  // not per axis: 40 m each way is 69 m
    if (tooFar(distance))
      throw LimitError(w + ": position is " + shown(distance) + " m from the room's centre" + limit_hint);
  };
  auto known = [&](const std::string& cls) {
    return !vocabulary || std::find(vocabulary->begin(), vocabulary->end(), cls) != vocabulary->end();
  };
  for (std::size_t i = 0; i < s.structure.size(); ++i) {
    const auto& st = s.structure[i];
    const std::string w = where + " structure[" + std::to_string(i) + "] (" + st.category + ")";
    checkBox(st.box, w);
    checkPlausible(st.box, w);
    if (st.mesh.empty()) throw FormatError(w + ": no mesh");
    // Structure may be of a class outside the vocabulary (it is fixed geometry).
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const auto& o = s.objects[i];
    const std::string w = where + " objects[" + std::to_string(i) + "] (" + o.category + ")";
    checkBox(o, w);
    checkPlausible(o, w);
    if (!known(o.category))
      throw FormatError(w + ": unknown category '" + o.category + "' for room type " + s.room_type);
  }
}

std::vector<AnchorScene> anchorsFromJson(const Json& j, const std::string& origin, const AnchorReadOptions& opt) {
  if (!j.is_object()) throw FormatError(origin + ": expected a JSON object");
  const Json& fmt = requireKey(j, "format", origin);
  if (!fmt.is_string() || fmt.get<std::string>() != "voxscene-anchors")
    throw FormatError(origin + ": format: expected \"voxscene-anchors\", got " + fmt.dump());
  const Json& ver = requireKey(j, "version", origin);
  if (!ver.is_number_integer() || ver.get<int>() != 1)
    throw FormatError(origin + ": version: expected 1, got " + ver.dump());
  const Json& scenes = requireKey(j, "scenes", origin);
  if (!scenes.is_array()) throw FormatError(origin + ": scenes: expected a list");

  std::map<std::string, std::vector<std::string>> vocabularies;  // room type -> classes
  std::vector<AnchorScene> out;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const Json& sj = scenes[i];
    const std::string where = origin + ": scenes[" + std::to_string(i) + "]";
    if (!sj.is_object()) throw FormatError(where + ": expected an object");
    AnchorScene s;
    s.scene_id = requireNonEmptyString(sj, "scene_id", where);
    const std::string swhere = where + " ('" + s.scene_id + "')";
    s.room_type = requireNonEmptyString(sj, "room_type", swhere);
    if (sj.contains("height")) s.height = number(sj["height"], swhere + ".height");
    if (sj.contains("floor")) {
      const Json& f = sj["floor"];
      if (!f.is_array()) throw FormatError(swhere + ".floor: expected a list of [x, z] pairs");
      for (std::size_t k = 0; k < f.size(); ++k) {
        const std::string w = swhere + ".floor[" + std::to_string(k) + "]";
        if (!f[k].is_array() || f[k].size() != 2) throw FormatError(w + ": expected [x, z], got " + f[k].dump());
        s.floor.emplace_back(number(f[k][0], w + "[0]"), number(f[k][1], w + "[1]"));
      }
      if (s.floor.size() >= 2 && s.floor.front() == s.floor.back()) s.floor.pop_back();
      if (!s.floor.empty()) s.floor = normalisePolygon(s.floor);
    }
    for (const char* key : {"structure", "objects"}) {
      if (!sj.contains(key)) continue;
      const Json& list = sj[key];
      if (!list.is_array()) throw FormatError(swhere + "." + key + ": expected a list");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string w = swhere + "." + key + "[" + std::to_string(k) + "]";
        Box b = parseBox(list[k], w);
        if (std::string(key) == "structure") {
          AnchorStructure st;
          st.category = b.category;
          st.mesh = requireNonEmptyString(list[k], "mesh", w);
          st.box = b;
          s.structure.push_back(std::move(st));
        } else {
          s.objects.push_back(std::move(b));
        }
      }
    }
    const std::vector<std::string>* vocab = nullptr;
    if (opt.check_categories &&
        isRoomType(s.room_type)) {
      auto it = vocabularies.find(s.room_type);
      if (it == vocabularies.end())
        it = vocabularies.emplace(s.room_type, ClassTable::load(s.room_type).classes()).first;
      vocab = &it->second;
    }
    validateAnchorScene(s, vocab, origin);
    out.push_back(std::move(s));
  }
  return out;
}

void requireUniqueSceneIds(const std::vector<AnchorScene>& scenes, const std::string& origin) {
  std::set<std::string> ids;
  for (const auto& s : scenes)
    if (!ids.insert(s.scene_id).second)
      throw FormatError(origin + ": scene_id '" + s.scene_id + "' appears twice (result folders are named by it)");
}

std::vector<AnchorScene> readAnchors(const fs::path& path, const AnchorReadOptions& opt) {
  const Json j = readJsonFile(path);
  std::vector<AnchorScene> scenes;
  try {
    scenes = anchorsFromJson(j, path.string(), opt);
  } catch (const Json::exception& e) {
    throw FormatError(path.string() + ": " + e.what());
  }
  requireUniqueSceneIds(scenes, path.string());
  // Absolute, so that the paths stay right when copied into result folders elsewhere.
  const fs::path dir = fs::absolute(path).parent_path();
  for (auto& s : scenes)
    for (auto& st : s.structure)
      if (fs::path(st.mesh).is_relative()) st.mesh = (dir / st.mesh).lexically_normal().string();
  return scenes;
}

Json anchorsToJson(const std::vector<AnchorScene>& scenes) {
  Json list = Json::array();
  for (const auto& s : scenes) {
    Json floor = Json::array();
    for (const auto& p : s.floor) floor.push_back(Json::array({round6(p.x), round6(p.y)}));
    Json structure = Json::array(), objects = Json::array();
    for (const auto& st : s.structure) {
      Json e = boxJson(st.box);
      e["category"] = st.category;
      e["mesh"] = st.mesh;
      structure.push_back(std::move(e));
    }
    for (const auto& o : s.objects) objects.push_back(boxJson(o));
    list.push_back(Json{{"scene_id", s.scene_id},
                        {"room_type", s.room_type},
                        {"floor", std::move(floor)},
                        {"height", round6(s.height)},
                        {"structure", std::move(structure)},
                        {"objects", std::move(objects)}});
  }
  return Json{{"format", "voxscene-anchors"}, {"version", 1}, {"scenes", std::move(list)}};
}

void writeAnchors(const fs::path& path, const std::vector<AnchorScene>& scenes) {
  for (const auto& s : scenes) validateAnchorScene(s, nullptr, path.string());
  writeJsonFileAtomic(path, anchorsToJson(scenes));
}

}  // namespace voxscene
