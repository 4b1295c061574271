#include "voxscene/physics/physics_settings.h"

#include <cmath>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/class_table.h"

namespace voxscene {
namespace {

// The number at obj[key] (kept at `out` when absent), within [lo, hi] (lo exclusive
// where `open_lo`).
void readNumber(const Json& obj, const std::string& key, const std::string& where, double lo, double hi,
                bool open_lo, double& out) {
  if (!obj.contains(key)) return;
  const Json& v = obj.at(key);
  const std::string w = where + "." + key;
  if (!v.is_number()) throw ConfigError(w + ": expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x) || x > hi || (open_lo ? x <= lo : x < lo))
    throw ConfigError(w + ": " + v.dump() + " is outside " + (open_lo ? "(" : "[") + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  out = x;
}

void refuseUnknownKeys(const Json& obj, const std::set<std::string>& known, const std::string& where) {
  if (!obj.is_object()) throw ConfigError(where + ": expected an object, got " + obj.dump());
  for (const auto& [k, v] : obj.items())
    if (!known.count(k)) throw ConfigError(where + "." + k + ": unknown key");
}

constexpr double kMaxDensity = 20000;  // kg/m^3: denser than any furniture, below osmium

}  // namespace

double PhysicsSettings::densityOf(const std::string& category) const {
  const auto it = density.find(category);
  return it == density.end() ? default_density : it->second;
}

PhysicsSettings physicsSettingsFromJson(const Json& j, const std::string& origin) {
  refuseUnknownKeys(j,
                    {"format", "seconds", "timestep", "friction", "pitch", "max_boxes", "max_boxes_touching",
                     "wall_thickness", "density", "fixed", "stable", "fell_over_deg", "thrown"},
                    origin);
  if (j.contains("format") && j.at("format") != "voxscene-physics-settings")
    throw ConfigError(origin + ".format: expected \"voxscene-physics-settings\", got " + j.at("format").dump());
  PhysicsSettings s;
  readNumber(j, "seconds", origin, 0, 60, true, s.seconds);
  readNumber(j, "timestep", origin, 0, 0.05, true, s.timestep);
  readNumber(j, "friction", origin, 0, 10, true, s.friction);
  double max_boxes = s.max_boxes, touching = s.max_boxes_touching, wall = s.wall_thickness, fell = s.fell_over_deg;
  readNumber(j, "max_boxes", origin, 1, 4096, false, max_boxes);
  readNumber(j, "max_boxes_touching", origin, 1, 4096, false, touching);
  readNumber(j, "wall_thickness", origin, 0, 10, true, wall);
  readNumber(j, "fell_over_deg", origin, 0, 180, true, fell);
  s.max_boxes = static_cast<int>(max_boxes);
  s.max_boxes_touching = static_cast<int>(touching);
  s.wall_thickness = static_cast<float>(wall);
  s.fell_over_deg = fell;
  if (j.contains("pitch")) {
    const Json& p = j.at("pitch");
    refuseUnknownKeys(p, {"room", "shelf", "structure"}, origin + ".pitch");
    double room = s.room_pitch, shelf = s.shelf_pitch, structure = s.structure_pitch;
    readNumber(p, "room", origin + ".pitch", 0, 0.5, true, room);
    readNumber(p, "shelf", origin + ".pitch", 0, 0.5, true, shelf);
    readNumber(p, "structure", origin + ".pitch", 0, 0.5, true, structure);
    s.room_pitch = float(room), s.shelf_pitch = float(shelf), s.structure_pitch = float(structure);
  }
  if (j.contains("density")) {
    const Json& d = j.at("density");
    if (!d.is_object()) throw ConfigError(origin + ".density: expected an object, got " + d.dump());
    for (const auto& [k, v] : d.items()) {
      double x = 0;
      readNumber(d, k, origin + ".density", 0, kMaxDensity, true, x);
      (k == "default" ? s.default_density : s.density[k]) = x;
    }
  }
  if (j.contains("fixed")) {
    const Json& f = j.at("fixed");
    if (!f.is_array()) throw ConfigError(origin + ".fixed: expected an array of class names, got " + f.dump());
    for (std::size_t i = 0; i < f.size(); ++i)
      s.fixed.insert(requireNonEmptyString(f[i], origin + ".fixed[" + std::to_string(i) + "]"));
  }
  if (j.contains("stable")) {
    refuseUnknownKeys(j.at("stable"), {"move", "turn_deg"}, origin + ".stable");
    readNumber(j.at("stable"), "move", origin + ".stable", 0, 10, true, s.stable_move);
    readNumber(j.at("stable"), "turn_deg", origin + ".stable", 0, 180, true, s.stable_turn_deg);
  }
  if (j.contains("thrown")) {
    refuseUnknownKeys(j.at("thrown"), {"speed", "move"}, origin + ".thrown");
    readNumber(j.at("thrown"), "speed", origin + ".thrown", 0, 1000, true, s.thrown_speed);
    readNumber(j.at("thrown"), "move", origin + ".thrown", 0, 100, true, s.thrown_move);
  }
  return s;
}

PhysicsSettings loadPhysicsSettings(const std::filesystem::path& path) {
  const std::filesystem::path p = path.empty() ? configsDir() / "physics.json" : path;
  try {
    return physicsSettingsFromJson(readJsonFile(p), p.string());
  } catch (const FormatError& e) {
    throw ConfigError(e.what());
  }
}

Json toJson(const PhysicsSettings& s) {
  Json density = {{"default", s.default_density}};
  for (const auto& [k, v] : s.density) density[k] = v;
  return {{"seconds", s.seconds},
          {"timestep", s.timestep},
          {"friction", s.friction},
          {"pitch", {{"room", s.room_pitch}, {"shelf", s.shelf_pitch}, {"structure", s.structure_pitch}}},
          {"max_boxes", s.max_boxes},
          {"max_boxes_touching", s.max_boxes_touching},
          {"wall_thickness", s.wall_thickness},
          {"density", density},
          {"fixed", s.fixed},
          {"stable", {{"move", s.stable_move}, {"turn_deg", s.stable_turn_deg}}},
          {"fell_over_deg", s.fell_over_deg},
          {"thrown", {{"speed", s.thrown_speed}, {"move", s.thrown_move}}}};
}

}  // namespace voxscene
