#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "io/upstream/upstream.h"
#include "voxscene/error.h"
#include "voxscene/util/limits.h"

// LayoutGPT: object lists of [category, {length, width, height, left, top, depth,
// orientation}] in pixels, docs/formats.md §4.
namespace voxscene::upstream {

namespace {

// A number, or a string holding one with a unit ("92px", "90 degrees").
double layoutNumber(const Json& v, const std::string& where) {
  double d = 0;
  if (v.is_number()) {
    d = v.get<double>();
  } else if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    d = std::strtod(s.c_str(), &end);
    std::string rest = asciiLower(std::string(end));
    rest.erase(std::remove_if(rest.begin(), rest.end(), [](unsigned char c) { return std::isspace(c); }), rest.end());
    if (end == s.c_str() || !(rest.empty() || rest == "px" || rest == "deg" || rest == "degree" || rest == "degrees"))
      throw FormatError(where + ": expected a number (optionally with px or degrees), got " + v.dump());
  } else {
    throw FormatError(where + ": expected a number, got " + v.dump());
  }
  if (!std::isfinite(d)) throw FormatError(where + ": value is not finite");
  if (std::abs(d) > 1e7)
    throw LimitError(where + ": " + v.dump() + " is implausible (more than 1e7 pixels or degrees)");
  return d;
}

}  // namespace

AnchorScene layoutGptScene(Context& ctx, const Json& sj, std::size_t k, const std::string& stem) {
  const std::string w0 = ctx.origin + ": scene " + std::to_string(k);
  Fields f;
  for (const char* key : {"scene_id", "room_type", "scene_type", "height", "floor", "floor_plan_vertices",
                          "floor_plan_faces", "px_per_metre", "room_size"})
    if (sj.contains(key) && !sj[key].is_null()) f[key] = arrayFromJson(sj[key], w0 + ": " + key);
  std::optional<std::string> id = textField(f, "scene_id", w0);
  if (!id && sj.contains("query_id") && (sj["query_id"].is_string() || sj["query_id"].is_number_integer()))
    id = sj["query_id"].is_string() ? sj["query_id"].get<std::string>()
                                    : std::to_string(sj["query_id"].get<long long>());
  AnchorScene s;
  s.scene_id = id && !id->empty() ? *id : stem + "_" + std::to_string(k);
  const std::string where = ctx.origin + ": scene '" + s.scene_id + "'";
  s.room_type = resolveRoomType(f, *ctx.opt, where);
  s.height = static_cast<float>(numberField(f, "height", where).value_or(ctx.opt->height));
  // The file's room (its floor, else its room size at the scale) before the user's floor.
  s.floor = floorField(f, where).value_or(Polygon2{});
  const Polygon2& known_floor = s.floor.empty() ? ctx.opt->floor : s.floor;

  // Room size in pixels, if stated.
  std::optional<glm::dvec2> room_px;
  if (auto it = f.find("room_size"); it != f.end()) {
    const NdArray& a = it->second;
    checkFinite(a, where + ": room_size");
    if (a.count() != 2 || !(a.num[0] > 0) || !(a.num[1] > 0))
      throw FormatError(where + ": room_size: expected [length, width] > 0 in pixels, got shape " + a.shapeString());
    room_px = glm::dvec2(a.num[0], a.num[1]);
  }
  // The scale: the option, the file's key, or the room size against the floor.
  double ppm = ctx.opt->px_per_metre;
  if (!(ppm > 0)) {
    const std::optional<double> in_file = numberField(f, "px_per_metre", where);
    if (in_file && !(*in_file > 0 && *in_file < 1e7))
      throw FormatError(where + ": px_per_metre: must be a positive number of pixels per metre, got " + num(*in_file));
    ppm = in_file.value_or(0.0);
  }
  if (!(ppm > 0) && room_px && !known_floor.empty()) {
    float lo = known_floor[0].x, hi = known_floor[0].x;
    for (const auto& p : known_floor) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    if (hi > lo) ppm = room_px->x / (hi - lo);
  }
  if (!(ppm > 0) || !std::isfinite(ppm))
    throw ConfigError(where +
                      ": LayoutGPT pixels need a scale: give px_per_metre (option or file), or room_size "
                      "(with a floor) in the file");
  if (s.floor.empty() && room_px) {
    const float hx = static_cast<float>(room_px->x / ppm / 2), hz = static_cast<float>(room_px->y / ppm / 2);
    s.floor = {{-hx, -hz}, {hx, -hz}, {hx, hz}, {-hx, hz}};
  }
  if (s.floor.empty() && !ctx.opt->floor.empty()) s.floor = normalisePolygon(ctx.opt->floor);
  if (s.floor.empty())
    throw ConfigError(where +
                      ": LayoutGPT positions are measured from the floor's min corner, but the scene has "
                      "no floor: give the room (room_size, option or file) or a floor in the file");
  glm::vec2 lo = s.floor[0];
  for (const auto& p : s.floor) lo = glm::min(lo, p);

  const ClassTable& table = ctx.table(s.room_type);
  const Json& list = requireKey(sj, "object_list", where);
  if (!list.is_array()) throw FormatError(where + ": object_list: expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ow = where + " object_list[" + std::to_string(i) + "]";
    const Json& e = list[i];
    if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_object())
      throw FormatError(ow + ": expected [category, {length, width, height, left, top, depth, orientation}], got " +
                        e.dump());
    const std::string name = e[0].get<std::string>();
    std::string cls;
    if (auto c = table.matchClass(name)) {
      cls = *c;
    } else {
      const auto [nearest, score] = table.nearestClass(name);
      if (score < ClassTable::kMinSimilarity)
        throw FormatError(ow + ": unknown category '" + name + "' for room type " + s.room_type +
                          " (the nearest class, '" + nearest + "', is too far: similarity " + num(score) + " of 2)");
      spdlog::warn("{}: category '{}' is no {} class; snapped to the nearest, '{}' (similarity {:.2f} of 2)", ow, name,
                   s.room_type, nearest, score);
      cls = nearest;
    }
    const Json& a = e[1];
    auto field = [&](const char* key) {
      return layoutNumber(requireKey(a, key, ow + " (" + name + ")"), ow + " (" + name + ")." + key);
    };
    const double length = field("length"), width = field("width"), height = field("height");
    const double left = field("left"), top = field("top"), depth = field("depth"), orient = field("orientation");
    const std::array<std::pair<const char*, double>, 3> extents = {
        {{"length", length}, {"width", width}, {"height", height}}};
    for (const auto& [key, v] : extents)
      if (!(v > 0)) throw FormatError(ow + " (" + name + ")." + key + ": must be a positive extent, got " + num(v));
    Box b;
    b.category = cls;
    b.size = glm::vec3(static_cast<float>(length / ppm / 2), static_cast<float>(height / ppm / 2),
                       static_cast<float>(width / ppm / 2));
    b.position = glm::vec3(lo.x + static_cast<float>(left / ppm), static_cast<float>(depth / ppm),
                           lo.y + static_cast<float>(top / ppm));
    b.angle = wrapAngle(static_cast<float>(orient * M_PI / 180.0));
    s.objects.push_back(std::move(b));
  }
  validateAnchorScene(s, &table.classes(), ctx.origin);
  return s;
}

}  // namespace voxscene::upstream
