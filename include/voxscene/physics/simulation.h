// A scene settled under gravity in MuJoCo (docs/formats.md §5c): the exported scene.xml
// loaded as it is and stepped for the settings' time; per object how far it moved and
// turned and what that means (stable, slid, dropped, lifted, fell over, thrown).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/io/json_fwd.h"
#include "voxscene/physics/physics_scene.h"

namespace voxscene {

struct ObjectMotion {
  int index = 0;
  std::string category;
  bool fixed = false;
  int boxes = 0;
  float pitch = 0.f;
  double mass = 0.0;
  glm::vec3 start{0.f}, end{0.f};         // body origin, room frame
  glm::mat3 start_turn{1.f}, end_turn{1.f};  // body orientation, room frame
  double move = 0.0, turn_deg = 0.0, tilt_deg = 0.0;
  double peak_horizontal_speed = 0.0;     // m/s
  std::string verdict;                    // see judgeMotion
};

// What the motion means, first match: "fixed", "stable" (moved < stable_move and turned
// < stable_turn_deg), "fell_over" (its up axis tilted > fell_over_deg), "thrown" (moved
// > thrown.move sideways, or faster than thrown.speed sideways), "dropped" (fell by >
// stable_move: it floated), "lifted" (rose by > stable_move: pushed out of something it
// was in), "slid" (sideways), "turned".
std::string judgeMotion(const ObjectMotion& m, const PhysicsSettings& s);

struct SceneSimulation {
  std::string scene_id, room_type;
  std::vector<ObjectMotion> objects;
  int free_objects = 0, stable = 0, skipped = 0, boxes = 0;
  float walls_moved = 0.f;      // PhysicsScene::walls_moved
  double stable_share = 1.0;    // of the free objects (1 where none)
  double floating_share = 0.0;  // R_f: the share of free objects that dropped
  double mean_move = 0.0, max_move = 0.0;  // metres, free objects
  double simulated_s = 0.0;
  double wall_s = 0.0;           // loading scene.xml and stepping it
  int peak_contacts = 0;        // the most contacts of a step
  int engine_warnings = 0;      // MuJoCo's warnings (an unstable step, too many contacts)
};

// Whether this build has MuJoCo (found by CMake at configure time), and its version;
// requirePhysicsEngine throws Error saying how to get it where it has not.
bool physicsEngineAvailable();
std::string physicsEngineVersion();
void requirePhysicsEngine();

// The counts, shares and moves of `s` from its objects' verdicts: free_objects, stable,
// stable_share, floating_share, mean_move, max_move.
void summarise(SceneSimulation& s);
// {"stable": 9, "fixed": 1, ...}: how many objects got each verdict.
Json verdictCounts(const std::vector<ObjectMotion>& objects);

// Loads `xml` (written by writeSceneMjcf for `scene`) in MuJoCo and steps it for
// settings.seconds. Throws Error naming `xml` with MuJoCo's message where it does not
// load, and where the build has no MuJoCo.
SceneSimulation simulateScene(const std::filesystem::path& xml, const PhysicsScene& scene,
                              const PhysicsSettings& settings);

// physics.json of a result folder: the scene's summary and every object's motion.
Json toJson(const SceneSimulation& s, const PhysicsSettings& settings);

}  // namespace voxscene
