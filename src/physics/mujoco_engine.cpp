// The MuJoCo half of the simulation (built only where CMake found libmujoco-dev; without
// it the command says how to get it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/physics/mjcf_export.h"
#include "voxscene/physics/simulation.h"

#ifdef VOXSCENE_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace voxscene {
namespace fs = std::filesystem;

#ifndef VOXSCENE_HAVE_MUJOCO

bool physicsEngineAvailable() { return false; }
std::string physicsEngineVersion() { return "none"; }

void requirePhysicsEngine() {
  throw Error("simulate: this voxscene was built without MuJoCo; install it (apt-get install libmujoco-dev, or "
              "scripts/setup.sh) and rebuild");
}

SceneSimulation simulateScene(const fs::path&, const PhysicsScene&, const PhysicsSettings&) {
  requirePhysicsEngine();
  return {};
}

#else

bool physicsEngineAvailable() { return true; }
std::string physicsEngineVersion() { return std::string("MuJoCo ") + mj_versionString(); }
void requirePhysicsEngine() {}

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// A body's orientation (MuJoCo's row-major xmat) in the room frame.
glm::mat3 roomTurn(const mjtNum* xmat) {
  glm::mat3 r;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) r[col][row] = static_cast<float>(xmat[3 * row + col]);
  return fromMjcfFrame(r);
}

glm::vec3 roomPosition(const mjtNum* xpos) {
  return fromMjcfFrame(glm::vec3(float(xpos[0]), float(xpos[1]), float(xpos[2])));
}

double angleDeg(const glm::mat3& a, const glm::mat3& b) {
  const glm::mat3 rel = glm::transpose(a) * b;
  const double c = std::clamp((rel[0][0] + rel[1][1] + rel[2][2] - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// MuJoCo's warnings (a full contact buffer, an unstable step) go to the log, not stderr
// unformatted; physics.json counts them.
void logMujocoWarning(const char* message) { spdlog::warn("MuJoCo: {}", message); }

bool runSteps(const mjModel* model, mjData* data, long steps, const std::vector<int>& body_ids,
              const std::vector<int>& dof, SceneSimulation& sim) {
  mj_forward(model, data);
  for (std::size_t i = 0; i < body_ids.size(); ++i) {
    sim.objects[i].start = roomPosition(data->xpos + 3 * body_ids[i]);
    sim.objects[i].start_turn = roomTurn(data->xmat + 9 * body_ids[i]);
    sim.objects[i].peak_horizontal_speed = 0;
  }
  sim.peak_contacts = 0;
  for (long s = 0; s < steps; ++s) {
    mj_step(model, data);
    sim.peak_contacts = std::max(sim.peak_contacts, data->ncon);
    for (std::size_t i = 0; i < body_ids.size(); ++i) {
      if (dof[i] < 0) continue;
      const mjtNum* v = data->qvel + dof[i];  // a free joint's linear velocity, world frame (z up)
      sim.objects[i].peak_horizontal_speed = std::max(sim.objects[i].peak_horizontal_speed, std::hypot(v[0], v[1]));
    }
  }
  sim.engine_warnings = 0;
  for (int w = 0; w < mjNWARNING; ++w) sim.engine_warnings += data->warning[w].number;
  return data->warning[mjWARN_CONTACTFULL].number == 0 && data->warning[mjWARN_CNSTRFULL].number == 0;
}

}  // namespace

SceneSimulation simulateScene(const fs::path& xml, const PhysicsScene& scene, const PhysicsSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  char error[1024] = "";
  std::unique_ptr<mjModel, ModelDeleter> model;
  {
    // MuJoCo's warning hook is one global and its XML loader is not documented as
    // thread-safe; scenes simulated at once load one at a time (milliseconds) and step
    // in parallel (each has its own model and data).
    static std::mutex loading;
    const std::lock_guard<std::mutex> lock(loading);
    mju_user_warning = logMujocoWarning;
    model.reset(mj_loadXML(xml.string().c_str(), nullptr, error, sizeof error));
  }
  if (!model) throw Error(xml.string() + ": MuJoCo cannot load it: " + error);

  SceneSimulation sim;
  sim.scene_id = scene.scene_id;
  sim.room_type = scene.room_type;
  sim.skipped = scene.skipped;
  sim.walls_moved = scene.walls_moved;
  std::vector<int> body_ids, dof;
  for (const PhysicsBody& b : scene.bodies) {
    const std::string name = "object_" + std::to_string(b.index);
    const int id = mj_name2id(model.get(), mjOBJ_BODY, name.c_str());
    if (id < 0) throw Error(xml.string() + ": no body " + name + " (not the scene it was written for)");
    body_ids.push_back(id);
    const int joint = model->body_jntadr[id];
    dof.push_back(joint >= 0 ? model->jnt_dofadr[joint] : -1);
    ObjectMotion m;
    m.index = b.index;
    m.category = b.category;
    m.fixed = b.fixed;
    m.boxes = static_cast<int>(b.compound.boxes.size());
    m.pitch = b.compound.pitch;
    m.mass = model->body_mass[id];
    sim.objects.push_back(m);
    sim.boxes += m.boxes;
  }
  const long steps = std::lround(settings.seconds / model->opt.timestep);
  // MuJoCo 2.2 preallocates contacts and constraint rows (the latter squared, so not
  // generously): where they ran full, again with twice the room.
  std::unique_ptr<mjData, DataDeleter> data;
  for (;;) {
    data.reset(mj_makeData(model.get()));
    if (!data) throw Error(xml.string() + ": MuJoCo could not allocate the simulation of " + std::to_string(sim.boxes) + " boxes");
    if (runSteps(model.get(), data.get(), steps, body_ids, dof, sim) || model->nconmax >= kMaxMujocoContacts) break;
    spdlog::info("{}: MuJoCo's contact buffer ran full; again with twice the room", xml.string());
    model->nconmax = std::min(2 * model->nconmax, kMaxMujocoContacts);
    model->njmax = kMujocoRowsPerContact * model->nconmax;
  }
  sim.simulated_s = steps * model->opt.timestep;

  for (std::size_t i = 0; i < body_ids.size(); ++i) {
    ObjectMotion& m = sim.objects[i];
    m.end = roomPosition(data->xpos + 3 * body_ids[i]);
    m.end_turn = roomTurn(data->xmat + 9 * body_ids[i]);
    m.move = glm::length(m.end - m.start);
    if (!std::isfinite(m.move)) m.move = 1e9;  // an exploded step
    m.turn_deg = angleDeg(m.start_turn, m.end_turn);
    const glm::vec3 up0 = m.start_turn * glm::vec3(0, 1, 0), up1 = m.end_turn * glm::vec3(0, 1, 0);
    m.tilt_deg = std::acos(std::clamp(double(glm::dot(up0, up1)), -1.0, 1.0)) * 180.0 / M_PI;
    m.verdict = judgeMotion(m, settings);
  }
  summarise(sim);
  sim.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sim;
}

#endif

}  // namespace voxscene
