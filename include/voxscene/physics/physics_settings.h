// How a result folder is simulated (configs/physics.json, docs/formats.md §5c): the
// simulated time and step, the collision compounds' pitch and cap, friction, a density
// per class, the classes fixed where they are (hanging lamps), and the thresholds of
// each object's verdict.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "voxscene/io/json_fwd.h"

namespace voxscene {

struct PhysicsSettings {
  double seconds = 2.0;    // simulated time
  double timestep = 0.002; // seconds
  double friction = 0.8;   // sliding friction of every contact
  float room_pitch = 0.02f, shelf_pitch = 0.005f, structure_pitch = 0.005f;  // metres
  int max_boxes = 48;      // per object; the pitch coarsens until they fit
  int max_boxes_touching = 192;  // per object whose coarse boxes reach into a neighbour's
  float wall_thickness = 0.1f;
  double default_density = 250;           // kg per m^3 of solid voxels
  std::map<std::string, double> density;  // per class
  std::set<std::string> fixed;            // classes welded where they are
  double stable_move = 0.02, stable_turn_deg = 5.0;  // a stable object moved less than both
  double fell_over_deg = 20.0;                       // tilt of its up axis
  double thrown_speed = 1.0, thrown_move = 0.25;     // m/s peak, metres

  double densityOf(const std::string& category) const;
  float objectPitch(bool shelf) const { return shelf ? shelf_pitch : room_pitch; }
};

// Parses and checks: unknown keys, a density <= 0 or above 20000 kg/m^3 (nothing
// furniture is made of), a pitch outside (0, 0.5] m, a timestep outside (0, 0.05] s,
// seconds outside (0, 60]: ConfigError naming `origin` and the key.
PhysicsSettings physicsSettingsFromJson(const Json& j, const std::string& origin);
// configs/physics.json of the data folder when `path` is empty.
PhysicsSettings loadPhysicsSettings(const std::filesystem::path& path = {});
Json toJson(const PhysicsSettings& s);

}  // namespace voxscene
