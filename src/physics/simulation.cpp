// The engine-independent half of the simulation: verdicts, the scene's summary, JSON.
#include "voxscene/physics/simulation.h"

#include <algorithm>
#include <cmath>

#include "voxscene/io/json_io.h"

namespace voxscene {

std::string judgeMotion(const ObjectMotion& m, const PhysicsSettings& s) {
  if (m.fixed) return "fixed";
  if (m.move < s.stable_move && m.turn_deg < s.stable_turn_deg) return "stable";
  if (m.tilt_deg > s.fell_over_deg) return "fell_over";
  const glm::vec3 d = m.end - m.start;
  const double sideways = std::hypot(d.x, d.z);
  if (sideways > s.thrown_move || m.peak_horizontal_speed > s.thrown_speed) return "thrown";
  if (d.y < -s.stable_move) return "dropped";
  if (d.y > s.stable_move) return "lifted";
  if (sideways >= s.stable_move) return "slid";
  return "turned";
}

void summarise(SceneSimulation& s) {
  int dropped = 0;
  double move_sum = 0;
  s.free_objects = s.stable = 0;
  s.max_move = 0;
  for (const ObjectMotion& m : s.objects) {
    if (m.fixed) continue;
    ++s.free_objects;
    s.stable += m.verdict == "stable";
    dropped += m.verdict == "dropped";
    move_sum += m.move;
    s.max_move = std::max(s.max_move, m.move);
  }
  const double n = std::max(1, s.free_objects);
  s.stable_share = s.free_objects ? s.stable / n : 1.0;
  s.floating_share = dropped / n;
  s.mean_move = move_sum / n;
}

Json verdictCounts(const std::vector<ObjectMotion>& objects) {
  Json counts = Json::object();
  for (const ObjectMotion& m : objects) counts[m.verdict] = counts.value(m.verdict, 0) + 1;
  return counts;
}

namespace {

Json vec3(const glm::vec3& v) { return Json::array({v.x, v.y, v.z}); }
double round4(double x) { return std::round(x * 1e4) / 1e4; }

}  // namespace

Json toJson(const SceneSimulation& s, const PhysicsSettings& settings) {
  Json objects = Json::array();
  for (const ObjectMotion& m : s.objects)
    objects.push_back({{"index", m.index},
                       {"category", m.category},
                       {"fixed", m.fixed},
                       {"boxes", m.boxes},
                       {"pitch", m.pitch},
                       {"mass", round4(m.mass)},
                       {"start", vec3(m.start)},
                       {"translation", vec3(m.end - m.start)},
                       {"move", round4(m.move)},
                       {"turn_deg", round4(m.turn_deg)},
                       {"tilt_deg", round4(m.tilt_deg)},
                       {"peak_horizontal_speed", round4(m.peak_horizontal_speed)},
                       {"verdict", m.verdict}});
  return {{"format", "voxscene-physics"},
          {"version", 1},
          {"scene_id", s.scene_id},
          {"room_type", s.room_type},
          {"engine", physicsEngineVersion()},
          {"settings", toJson(settings)},
          {"summary",
           {{"objects", s.objects.size()},
            {"free_objects", s.free_objects},
            {"stable", s.stable},
            {"stable_share", round4(s.stable_share)},
            {"floating_share", round4(s.floating_share)},
            {"mean_move", round4(s.mean_move)},
            {"max_move", round4(s.max_move)},
            {"verdicts", verdictCounts(s.objects)},
            {"skipped", s.skipped},
            {"walls_moved", round4(s.walls_moved)},
            {"boxes", s.boxes},
            {"simulated_s", s.simulated_s},
            {"wall_s", round4(s.wall_s)},
            {"peak_contacts", s.peak_contacts},
            {"engine_warnings", s.engine_warnings}}},
          {"objects", objects}};
}

}  // namespace voxscene
