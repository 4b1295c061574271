#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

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

// The room as a released file's prompt states it (run_layoutgpt_3d.py):
// "Condition:\nRoom Type: bedroom\nRoom Size: max length 270px, max width 252px\n".
struct PromptRoom {
  std::optional<std::string> type;   // as written ("living room & dining room")
  std::optional<glm::dvec2> size;    // (length along x, width along z), in `unit`
  bool metres = false;               // the unit is "m" (else pixels)
};

// "Room Size: max length <L><unit>, max width <W><unit>" (lower-cased), read by hand:
// a regular expression over a line of a user's file can take exponential time or
// overflow the stack on a long run of digits or spaces.
class RoomSizeLine {
 public:
  RoomSizeLine(const std::string& lower, const std::string& line, const std::string& where)
      : s_(lower), line_(line), where_(where) {}

  // (length, width) and whether the unit is metres.
  std::pair<glm::dvec2, bool> parse() {
    word("room size:");
    word("max length");
    const double length = number("max length");
    const std::string u1 = unit();
    word(",");
    word("max width");
    const double width = number("max width");
    const std::string u2 = unit();
    spaces();
    if (at_ != s_.size() || u1 != u2) bad();
    return {glm::dvec2(length, width), u1 == "m"};
  }

 private:
  // Numbers longer than this are no room size (and would overflow the conversion).
  static constexpr std::size_t kMaxDigits = 16;

  [[noreturn]] void bad() const {
    throw FormatError(where_ + ": prompt: expected \"Room Size: max length <L>px, max width <W>px\" (or m), got \"" +
                      line_.substr(0, 120) + (line_.size() > 120 ? "..." : "") + "\"");
  }
  void spaces() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t')) ++at_;
  }
  void word(const char* w) {
    spaces();
    const std::size_t n = std::char_traits<char>::length(w);
    if (s_.compare(at_, n, w) != 0) bad();
    at_ += n;
  }
  double number(const char* field) {
    spaces();
    const std::size_t start = at_;
    while (at_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[at_]))) ++at_;
    if (at_ == start) bad();
    if (at_ < s_.size() && s_[at_] == '.') {
      ++at_;
      while (at_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[at_]))) ++at_;
    }
    if (at_ - start > kMaxDigits)
      throw LimitError(where_ + ": prompt: Room Size: " + field + " is a number of " + std::to_string(at_ - start) +
                       " characters (at most " + std::to_string(kMaxDigits) + ")");
    return std::strtod(s_.substr(start, at_ - start).c_str(), nullptr);
  }
  std::string unit() {
    spaces();
    for (const char* u : {"px", "m"})
      if (s_.compare(at_, std::char_traits<char>::length(u), u) == 0) {
        at_ += std::char_traits<char>::length(u);
        return u;
      }
    return "";
  }

  const std::string& s_;
  const std::string& line_;
  const std::string& where_;
  std::size_t at_ = 0;
};

PromptRoom parsePrompt(const std::string& prompt, const std::string& where) {
  PromptRoom r;
  std::size_t b = 0;
  while (b <= prompt.size()) {
    std::size_t e = prompt.find('\n', b);
    if (e == std::string::npos) e = prompt.size();
    const std::string line = trimmed(prompt.substr(b, e - b));
    b = e + 1;
    const std::string lower = asciiLower(line);
    if (lower.rfind("room type:", 0) == 0) {
      r.type = trimmed(line.substr(10));
    } else if (lower.rfind("room size:", 0) == 0) {
      const auto [size, metres] = RoomSizeLine(lower, line, where).parse();
      r.size = size;
      r.metres = metres;
      if (!(r.size->x > 0) || !(r.size->y > 0))
        throw FormatError(where + ": prompt: Room Size must be positive, got \"" + line.substr(0, 120) + "\"");
    }
  }
  return r;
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
  PromptRoom prompt;
  const bool has_prompt = sj.contains("prompt") && !sj["prompt"].is_null();
  if (has_prompt) {
    if (!sj["prompt"].is_string()) throw FormatError(where + ": prompt: expected a string");
    prompt = parsePrompt(sj["prompt"].get<std::string>(), where);
  }
  // The room type: the option, the file's keys, else the prompt's Room Type.
  if (ctx.opt->room_type.empty() && !f.count("room_type") && !f.count("scene_type") && prompt.type) {
    const std::optional<std::string> t = ctx.vocabulary().roomType(*prompt.type);
    if (!t)
      throw ConfigError(where + ": prompt: Room Type '" + *prompt.type + "' is not in " +
                        ctx.vocabulary().file.string() + " (room_types); give the room type (room_type)");
    s.room_type = *t;
  } else {
    s.room_type = resolveRoomType(f, *ctx.opt, where);
  }
  s.height = static_cast<float>(numberField(f, "height", where).value_or(ctx.opt->height));
  // The floors known besides the room size: the file's, the user's for this scene, the user's for all.
  s.floor = floorField(f, where).value_or(Polygon2{});
  Polygon2 user_floor;
  if (auto it = ctx.opt->floors.find(s.scene_id); it != ctx.opt->floors.end()) user_floor = normalisePolygon(it->second);
  const bool per_scene_floor = !user_floor.empty();
  if (user_floor.empty() && !ctx.opt->floor.empty()) user_floor = normalisePolygon(ctx.opt->floor);
  const Polygon2& known_floor = s.floor.empty() ? user_floor : s.floor;

  // Room size in pixels: the file's room_size, else the prompt's.
  std::optional<glm::dvec2> room_px;
  if (auto it = f.find("room_size"); it != f.end()) {
    const NdArray& a = it->second;
    checkFinite(a, where + ": room_size");
    if (a.count() != 2 || !(a.num[0] > 0) || !(a.num[1] > 0))
      throw FormatError(where + ": room_size: expected [length, width] > 0 in pixels, got shape " + a.shapeString());
    room_px = glm::dvec2(a.num[0], a.num[1]);
  } else if (prompt.size) {
    room_px = prompt.size;
  }
  // The scale: the option, the file's key, metres in the prompt, the release's fixed
  // scale for the room type, else the room size against a floor the user gave.
  double ppm = ctx.opt->px_per_metre;
  std::string scale_from = "px_per_metre";
  if (!(ppm > 0)) {
    const std::optional<double> in_file = numberField(f, "px_per_metre", where);
    if (in_file && !(*in_file > 0 && *in_file < 1e7))
      throw FormatError(where + ": px_per_metre: must be a positive number of pixels per metre, got " + num(*in_file));
    ppm = in_file.value_or(0.0);
  }
  if (!(ppm > 0) && has_prompt && prompt.metres) ppm = 1.0, scale_from = "the prompt's metres";
  if (!(ppm > 0) && has_prompt && !f.count("room_size")) {
    if (const auto fixed = ctx.vocabulary().fixedScale(s.room_type)) ppm = *fixed, scale_from = "the release's scale";
  }
  if (!(ppm > 0) && room_px && !known_floor.empty()) {
    const glm::vec2 ext = polygonBounds(known_floor).extent();
    if (ext.x > 0) {
      ppm = room_px->x / ext.x;
      scale_from = "the floor";
      const double z_m = room_px->y / ppm;
      if (std::abs(z_m - ext.y) > 0.05 * ext.y)
        spdlog::warn("{}: the room is {} x {} px; at the scale of the floor's x extent ({:.3f} m, {:.2f} px/m) its z "
                     "extent is {:.3f} m, the floor's {:.3f} m",
                     where, num(room_px->x), num(room_px->y), ext.x, ppm, z_m, ext.y);
    }
  }
  if (!(ppm > 0) || !std::isfinite(ppm)) {
    if (has_prompt && room_px)
      throw ConfigError(where + ": the absolute scale is missing: LayoutGPT's " + s.room_type +
                        " pixels are normalised (the room's shorter side is 256 px); give the scale "
                        "(px_per_metre), a floor per scene (floors) or the room's floor (floor, e.g. a room size)");
    throw ConfigError(where +
                      ": LayoutGPT pixels need a scale: give px_per_metre (option or file), or room_size "
                      "(with a floor) in the file");
  }
  spdlog::debug("{}: {} px per metre, from {}", where, num(ppm), scale_from);
  if (s.floor.empty() && per_scene_floor) s.floor = user_floor;
  if (s.floor.empty() && room_px) {
    const float hx = static_cast<float>(room_px->x / ppm / 2), hz = static_cast<float>(room_px->y / ppm / 2);
    s.floor = {{-hx, -hz}, {hx, -hz}, {hx, hz}, {-hx, hz}};
  }
  if (s.floor.empty()) s.floor = user_floor;
  if (s.floor.empty())
    throw ConfigError(where +
                      ": LayoutGPT positions are measured from the floor's min corner, but the scene has "
                      "no floor: give the room (room_size, option or file) or a floor in the file");
  const glm::vec2 lo = polygonBounds(s.floor).lo;

  const ClassTable& table = ctx.table(s.room_type);
  const Json& list = requireKey(sj, "object_list", where);
  if (!list.is_array()) throw FormatError(where + ": object_list: expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string entry = "object_list[" + std::to_string(i) + "]";
    const std::string ow = where + " " + entry;
    const Json& e = list[i];
    if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_object())
      throw FormatError(ow + ": expected [category, {length, width, height, left, top, depth, orientation}], got " +
                        e.dump());
    const std::string name = e[0].get<std::string>();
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
    b.size = glm::vec3(static_cast<float>(length / ppm / 2), static_cast<float>(height / ppm / 2),
                       static_cast<float>(width / ppm / 2));
    b.position = glm::vec3(lo.x + static_cast<float>(left / ppm), static_cast<float>(depth / ppm),
                           lo.y + static_cast<float>(top / ppm));
    b.angle = wrapAngle(static_cast<float>(orient * M_PI / 180.0));
    const std::optional<std::string> cls = ctx.classOrDrop(table, name, b, where, entry, s);
    if (!cls) continue;
    b.category = *cls;
    s.objects.push_back(std::move(b));
  }
  validateAnchorScene(s, &table.classes(), ctx.origin);
  return s;
}

}  // namespace voxscene::upstream
