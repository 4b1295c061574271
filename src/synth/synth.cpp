#include "voxscene/synth/synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "synth/synth_detail.h"
#include "voxscene/config.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/synth/noise.h"
#include "voxscene/util/cores.h"
#include "voxscene/util/progress.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {
using namespace synth;

constexpr float kContactPitch = 0.01f;  // metres; meshes never interpenetrate by more than ~1.3 pitches

double r6(double v) { return std::round(v * 1e6) / 1e6; }

const char* rawTypeOf(const std::string& room_type) {
  if (room_type == "bedroom") return "Bedroom";
  if (room_type == "livingroom") return "LivingRoom";
  if (room_type == "diningroom") return "DiningRoom";
  return "Shelf";
}

Json archMesh(const std::string& uid, const std::string& type, const std::vector<glm::vec3>& xyz,
              const std::vector<glm::ivec3>& faces) {
  Json jx = Json::array(), jf = Json::array();
  for (const auto& v : xyz) {
    jx.push_back(r6(v.x));
    jx.push_back(r6(v.y));
    jx.push_back(r6(v.z));
  }
  for (const auto& f : faces) {
    jf.push_back(f.x);
    jf.push_back(f.y);
    jf.push_back(f.z);
  }
  return Json{{"uid", uid}, {"type", type}, {"xyz", std::move(jx)}, {"faces", std::move(jf)}};
}

Json vec3(const glm::vec3& v) { return Json::array({r6(v.x), r6(v.y), r6(v.z)}); }

// The 3D-FRONT house of one plan (docs/formats.md §2): one room, house frame = room frame +
// house_offset.
Json houseJson(const Plan& plan) {
  const glm::vec3 off = plan.house_offset;
  Json furniture = Json::array(), meshes = Json::array(), children = Json::array();
  // Architecture: floor, ceiling, one inner wall quad an edge.
  std::vector<glm::vec3> floor_xyz, ceil_xyz;
  for (const auto& p : plan.floor) {
    floor_xyz.emplace_back(p.x + off.x, 0.f, p.y + off.z);
    ceil_xyz.emplace_back(p.x + off.x, plan.height, p.y + off.z);
  }
  const auto tris = triangulatePolygon(plan.floor);
  std::vector<glm::ivec3> ceil_tris;
  for (const auto& t : tris) ceil_tris.emplace_back(t.x, t.z, t.y);  // facing down
  meshes.push_back(archMesh("mesh-floor", "Floor", floor_xyz, tris));
  meshes.push_back(archMesh("mesh-ceiling", "Ceiling", ceil_xyz, ceil_tris));
  for (std::size_t i = 0; i < plan.floor.size(); ++i) {
    const glm::vec3 a = floor_xyz[i], b = floor_xyz[(i + 1) % plan.floor.size()];
    const glm::vec3 up(0.f, plan.height, 0.f);
    meshes.push_back(archMesh("mesh-wall-" + std::to_string(i), "WallInner", {a, b, b + up, a + up},
                              {{0, 1, 2}, {0, 2, 3}}));
  }
  for (std::size_t i = 0; i < meshes.size(); ++i)
    children.push_back(Json{{"ref", meshes[i]["uid"]},
                            {"instanceid", "mesh/" + std::to_string(i)},
                            {"pos", Json::array({0, 0, 0})},
                            {"rot", Json::array({0, 0, 0, 1})},
                            {"scale", Json::array({1, 1, 1})}});
  // Furniture: structure first, then the objects.
  std::vector<const Placement*> all;
  for (const auto& p : plan.structure) all.push_back(&p);
  for (const auto& p : plan.objects) all.push_back(&p);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Placement& p = *all[i];
    const std::string uid = "furniture-" + std::to_string(i);
    furniture.push_back(Json{{"uid", uid},
                             {"jid", p.model_id},
                             {"valid", true},
                             {"title", p.cls},
                             {"size", vec3(2.f * p.box.size)}});
    const double half = 0.5 * static_cast<double>(quarterAngle(p.k));
    children.push_back(Json{{"ref", uid},
                            {"instanceid", "furniture/" + std::to_string(i)},
                            {"pos", vec3(p.pos + off)},
                            {"rot", Json::array({0, r6(std::sin(half)), 0, r6(std::cos(half))})},
                            {"scale", Json::array({1, 1, 1})}});
  }
  double area = std::abs(signedArea(plan.floor));
  Json room{{"type", plan.raw_type},
            {"instanceid", plan.room_instance},
            {"size", r6(area)},
            {"pos", Json::array({0, 0, 0})},
            {"rot", Json::array({0, 0, 0, 1})},
            {"scale", Json::array({1, 1, 1})},
            {"children", std::move(children)}};
  return Json{{"uid", plan.house_id},
              {"jobid", "voxscene-synth"},
              {"furniture", std::move(furniture)},
              {"mesh", std::move(meshes)},
              {"scene", Json{{"uid", plan.house_id}, {"room", Json::array({std::move(room)})}}}};
}

AnchorScene anchorsOf(const Plan& plan, const std::vector<Box>& objects) {
  AnchorScene a;
  a.scene_id = plan.house_id + "_" + plan.room_instance;
  a.room_type = plan.room_type;
  a.floor = plan.floor;
  a.height = plan.height;
  for (const auto& s : plan.structure)
    a.structure.push_back({s.cls, "../future/" + s.model_id + "/raw_model.obj", s.box});
  a.objects = objects;
  return a;
}

std::vector<Box> boxesOf(const Plan& plan) {
  std::vector<Box> out;
  for (const auto& o : plan.objects) out.push_back(o.box);
  return out;
}

// Distance from a point to the floor outline (x–z).
float distanceToWalls(const Polygon2& poly, glm::vec2 p) {
  float best = 1e30f;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const glm::vec2 d = b - a;
    const float t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.f, 1.f);
    best = std::min(best, glm::length(p - (a + t * d)));
  }
  return best;
}

bool isBed(const std::string& cls) { return cls == "double_bed" || cls == "single_bed" || cls == "kids_bed"; }

// Hard-links (or copies) every file of a model folder.
void linkModel(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(from)) {
    if (!e.is_regular_file()) continue;
    const fs::path dest = to / e.path().filename();
    fs::remove(dest, ec);
    fs::create_hard_link(e.path(), dest, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(e.path(), dest, fs::copy_options::overwrite_existing, ec);
      if (ec) throw IoError("cannot copy " + e.path().string() + " to " + dest.string() + ": " + ec.message());
    }
  }
}

// ---------------------------------------------------------------------------------
// The steps of runSynth.

void checkSynthOptions(const SynthOptions& opt) {
  const std::vector<std::string> types = {"bedroom", "livingroom", "diningroom", "shelf"};
  if (std::find(types.begin(), types.end(), opt.room_type) == types.end())
    throw ConfigError("synth: room_type '" + opt.room_type + "' is not one of bedroom, livingroom, diningroom, shelf");
  if (opt.count < 1) throw ConfigError("synth: count must be at least 1");
  for (float share : {opt.holdout_share, opt.val_share, opt.test_share})
    if (!(share >= 0.f && share < 1.f)) throw ConfigError("synth: shares must be in [0, 1)");
  if (opt.val_share + opt.test_share >= 1.f) throw ConfigError("synth: val_share + test_share must be below 1");
}

// Every classified model of the CAD folder, with its bounds; implausible ones skipped.
ModelPool loadModelPool(const FutureDatabase& db, const ClassTable& table) {
  ModelPool pool;
  for (const auto& m : db.models()) {
    const auto cls = table.classOf(m.category);
    if (!cls) continue;
    Aabb b;
    try {
      b = db.modelBounds(m.model_id);
    } catch (const Error& e) {
      spdlog::warn("synth: {} skipped: {}", m.model_id, e.what());
      continue;
    }
    const glm::vec3 e = b.extent();
    if (b.empty() || std::min({e.x, e.y, e.z}) < 0.005f || std::max({e.x, e.y, e.z}) > 6.f) {
      spdlog::warn("synth: {} skipped: implausible size {:.3f} x {:.3f} x {:.3f} m", m.model_id, e.x, e.y, e.z);
      continue;
    }
    pool.by_class[*cls].push_back({m.model_id, *cls, b, false});
  }
  return pool;
}

// The hold-out: a seeded share of each class's models, seen only in test scenes. Marks
// them in `pool` and returns the ids by class (holdout.json).
Json holdOutModels(ModelPool& pool, const SynthOptions& opt) {
  Json holdout = Json::object();
  for (auto& [cls, models] : pool.by_class) {
    const int n = static_cast<int>(models.size());
    int held = n >= 2 && opt.holdout_share > 0.f
                   ? std::max(1, static_cast<int>(std::lround(opt.holdout_share * n)))
                   : 0;
    held = std::min(held, n - 1);
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    Rng rng(mixSeed(opt.seed, fnv1a64("holdout/" + cls)));
    libstdcxx::shuffle(order.begin(), order.end(), rng);
    Json ids = Json::array();
    for (int i = 0; i < held; ++i) models[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])].held_out = true;
    for (const auto& m : models)
      if (m.held_out) ids.push_back(m.id);
    holdout[cls] = std::move(ids);
  }
  return holdout;
}

// A room type's anchor class (a bed, a sofa, a dining table) must have models.
void requireAnchorClasses(const ModelPool& pool, const SynthOptions& opt) {
  const bool shelf = opt.room_type == "shelf";
  const std::vector<std::string> needed =
      opt.room_type == "bedroom" ? std::vector<std::string>{"double_bed|single_bed|kids_bed"}
      : opt.room_type == "livingroom"
          ? std::vector<std::string>{"multi_seat_sofa|loveseat_sofa|l_shaped_sofa|lazy_sofa"}
      : opt.room_type == "diningroom" ? std::vector<std::string>{"dining_table"}
                                      : std::vector<std::string>{};
  for (const auto& alternatives : needed) {
    bool any = false;
    std::stringstream ss(alternatives);
    for (std::string c; std::getline(ss, c, '|');) any = any || pool.has(c);
    if (!any)
      throw ConfigError("synth: " + opt.future.string() + " has no model of class " + alternatives + " (room type " +
                        opt.room_type + ")");
  }
  if (shelf && pool.by_class.empty())
    throw ConfigError("synth: " + opt.future.string() + " has no model of a shelf item class");

}

// Splits: a seeded permutation of the scene indices; per scene "train", "val" or "test".
std::vector<std::string> assignSplits(const SynthOptions& opt) {
  std::vector<std::string> split(static_cast<std::size_t>(opt.count), "train");
  std::vector<int> perm(static_cast<std::size_t>(opt.count));
  std::iota(perm.begin(), perm.end(), 0);
  Rng rng(mixSeed(opt.seed, fnv1a64("splits")));
  libstdcxx::shuffle(perm.begin(), perm.end(), rng);
  int n_test = static_cast<int>(std::lround(opt.test_share * opt.count));
  int n_val = static_cast<int>(std::lround(opt.val_share * opt.count));
  if (opt.count >= 3 && opt.test_share > 0.f) n_test = std::max(n_test, 1);
  if (opt.count >= 3 && opt.val_share > 0.f) n_val = std::max(n_val, 1);
  for (int i = 0; i < opt.count; ++i)
    if (i < n_test) split[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])] = "test";
    else if (i < n_test + n_val) split[static_cast<std::size_t>(perm[static_cast<std::size_t>(i)])] = "val";
  return split;
}

// Layouts, in parallel; each scene has its own generator, so threads do not matter.
// Throws naming the first scene that found no layout.
std::vector<Plan> layoutScenes(const LayoutContext& ctx, const std::vector<std::string>& split, const SynthOptions& opt) {
  const bool shelf = opt.room_type == "shelf";
  std::vector<Plan> plans(static_cast<std::size_t>(opt.count));
  std::vector<std::string> failures(plans.size());
  Progress progress("synth " + opt.room_type, plans.size());
  {
    const int nthreads =
        threadsOr(opt.threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(nthreads));
    tbb::parallel_for(std::size_t(0), plans.size(), [&](std::size_t i) {
      Plan& plan = plans[i];
      plan.index = static_cast<int>(i);
      plan.split = split[i];
      plan.room_type = opt.room_type;
      plan.raw_type = rawTypeOf(opt.room_type);
      char buf[64];
      std::snprintf(buf, sizeof buf, "synth-%s-s%llu-%05zu", opt.room_type.c_str(),
                    static_cast<unsigned long long>(opt.seed), i);
      plan.house_id = buf;
      plan.room_instance = plan.raw_type + "-" + std::to_string(i);
      Rng rng(mixSeed(opt.seed, i));
      plan.house_offset = glm::vec3(uniformIntMod(rng, -40, 40) * 0.5f, 0.f, uniformIntMod(rng, -40, 40) * 0.5f);
      bool ok = false;
      try {
        for (plan.attempts = 1; plan.attempts <= 40 && !ok; ++plan.attempts)
          ok = shelf ? layoutShelf(ctx, rng, plan) : layoutRoom(ctx, rng, plan);
        --plan.attempts;
        if (!ok) failures[i] = "no layout met the rules in 40 attempts";
      } catch (const std::exception& e) {
        failures[i] = e.what();
      }
      progress.step();
    });
  }
  progress.done();
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (!failures[i].empty())
      throw Error("synth: scene " + plans[i].house_id + ": " + failures[i]);
  return plans;
}

// The output CAD folder: the input models the scenes use (linked), then the generated
// ones (shelves); returns how many models it lists.
int writeCadFolder(const std::vector<Plan>& plans, const SynthOptions& opt) {
  const fs::path out_future = opt.out / "future";
  fs::create_directories(out_future);
  std::set<std::string> used;
  for (const auto& p : plans)
    for (const auto* list : {&p.objects, &p.structure})
      for (const auto& o : *list)
        if (o.model) used.insert(o.model_id);
  const Json info_in = readJsonFile(opt.future / "model_info.json");
  Json info_out = Json::array();
  for (const auto& e : info_in)
    if (e.is_object() && e.contains("model_id") && e["model_id"].is_string() &&
        used.count(e["model_id"].get<std::string>())) {
      const std::string id = e["model_id"].get<std::string>();
      linkModel(opt.future / id, out_future / id);
      info_out.push_back(e);
      used.erase(id);  // a repeated entry: the first one, as FutureDatabase does
    }
  for (const auto& p : plans)
    for (const auto& [id, mesh] : p.generated) {
      fs::create_directories(out_future / id);
      writeObj(out_future / id / "raw_model.obj", *mesh);
      info_out.push_back(Json{{"model_id", id},
                              {"super-category", "Cabinet/Shelf/Desk"},
                              {"category", "Shelf"},
                              {"style", nullptr},
                              {"theme", nullptr},
                              {"material", "Wood"},
                              {"name", "parametric board shelf"},
                              {"creator", "voxscene synth"},
                              {"license", "CC0-1.0"}});
    }
  writeJsonFileAtomic(out_future / "model_info.json", info_out);
  if (fs::exists(opt.future / "ATTRIBUTION.md"))
    fs::copy_file(opt.future / "ATTRIBUTION.md", out_future / "ATTRIBUTION.md", fs::copy_options::overwrite_existing);
  return static_cast<int>(info_out.size());
}

// How often the layout rules hold in the scenes (synth.json "stats").
class RuleStats {
 public:
  void add(const Plan& p) {
    ++scenes_;
    objects += static_cast<double>(p.objects.size());
    if (p.floor.size() > 4) ++lshape;
    for (const auto& o : p.objects) {
      class_counts["class_" + o.cls] += 1;
      const glm::vec2 f = rotateQuarter(o.k, {0.f, 1.f});
      const glm::vec2 back = glm::vec2(o.box.position.x, o.box.position.z) - f * o.box.size.z;
      const bool at_wall = distanceToWalls(p.floor, back) <= 0.2f;
      if (isBed(o.cls)) {
        ++beds;
        beds_wall += at_wall;
      }
      if (o.cls == "wardrobe" || o.cls == "bookshelf" || o.cls == "tv_stand") {
        ++wall_items;
        wall_items_ok += at_wall;
      }
      // Seats face what they belong to: chairs the nearest table or desk within 1.2 m,
      // sofas a coffee table or TV stand in front of them.
      const bool chair = o.cls == "chair" || o.cls == "dining_chair";
      const bool sofa = o.cls.find("sofa") != std::string::npos;
      if (chair || sofa) {
        float best = 1e9f;
        const Placement* target = nullptr;
        for (const auto& t : p.objects) {
          const bool is_target = chair ? (t.cls == "dining_table" || t.cls == "desk" || t.cls == "table" ||
                                          t.cls == "dressing_table")
                                       : (t.cls == "coffee_table" || t.cls == "tv_stand");
          if (!is_target) continue;
          const float d = glm::length(glm::vec2(t.box.position.x - o.box.position.x, t.box.position.z - o.box.position.z));
          if (d < best) {
            best = d;
            target = &t;
          }
        }
        const std::string key = chair ? "chairs" : "sofas";
        if (target && best <= (chair ? 1.2f : 4.f)) {
          const glm::vec2 to = glm::normalize(
              glm::vec2(target->box.position.x - o.box.position.x, target->box.position.z - o.box.position.z));
          facing[key + "_facing_their_table_share"] += glm::dot(to, f) > 0.5f;
          facing[key + "_with_table"] += 1;
        }
      }
      if (o.cls == "nightstand") {
        ++ns;
        // Beside a bed: next to its long side, in its head half.
        bool beside = false;
        for (const auto& b : p.objects) {
          if (!isBed(b.cls)) continue;
          const glm::vec3 l = b.box.toLocal(o.box.position);
          beside = beside || (std::abs(l.x) <= b.box.size.x + o.box.size.x + 0.3f && std::abs(l.x) >= b.box.size.x &&
                              l.z <= 0.f);
        }
        ns_by_bed += beside;
      }
    }
  }
  void finish(SynthResult& result) {
    const double n = static_cast<double>(scenes_);
    result.stats["scenes"] = n;
    result.stats["objects_per_scene_mean"] = objects / n;
    result.stats["l_shaped_share"] = lshape / n;
    if (beds > 0) result.stats["beds_against_wall_share"] = beds_wall / beds;
    if (beds > 0) result.stats["beds_per_bedroom"] = beds / n;
    if (ns > 0) result.stats["nightstands_beside_bed_share"] = ns_by_bed / ns;
    if (wall_items > 0) result.stats["wardrobe_bookshelf_tv_against_wall_share"] = wall_items_ok / wall_items;
    for (const auto& [k, v] : class_counts) result.stats[k] = v;
    for (const char* key : {"chairs", "sofas"})
      if (facing[std::string(key) + "_with_table"] > 0)
        result.stats[std::string(key) + "_facing_their_table_share"] =
            facing[std::string(key) + "_facing_their_table_share"] / facing[std::string(key) + "_with_table"];
    int mn = 1 << 30, mx = 0;
    for (const auto& sc : result.scenes) {
      mn = std::min(mn, sc.objects);
      mx = std::max(mx, sc.objects);
    }
    result.stats["objects_min"] = mn;
    result.stats["objects_max"] = mx;
  }

 private:
  std::size_t scenes_ = 0;
  double objects = 0, beds = 0, beds_wall = 0, ns = 0, ns_by_bed = 0, wall_items = 0, wall_items_ok = 0, lshape = 0;
  std::map<std::string, double> class_counts, facing;  // per class; seats facing their table
};

}  // namespace

SynthResult runSynth(const SynthOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  checkSynthOptions(opt);
  const bool shelf = opt.room_type == "shelf";
  float s = opt.voxel_size;
  if (!(s > 0.f)) s = loadConfig(configsDir() / (shelf ? "shelf_cpu.json" : "room_cpu.json")).voxel.voxel_size;
  const fs::path profiles_path = opt.noise_profiles.empty() ? configsDir() / "noise_profiles.json" : opt.noise_profiles;
  const std::vector<NoiseProfile> profiles = loadNoiseProfiles(profiles_path);

  const FutureDatabase db = FutureDatabase::open(opt.future);
  ModelPool pool = loadModelPool(db, ClassTable::load(opt.room_type));
  Json holdout = holdOutModels(pool, opt);
  requireAnchorClasses(pool, opt);
  const std::vector<std::string> split = assignSplits(opt);

  VoxelCache cache(db, s, opt.voxelize);
  // Room furniture may touch: the contact world compares 1 cm solids less their outer
  // layer where boxes overlap (synth_detail.h).
  VoxelCache cores(db, kContactPitch, opt.voxelize, 1, true);
  const LayoutContext ctx{pool, cache, db, s, opt.seed, shelf ? nullptr : &cores};
  const std::vector<Plan> plans = layoutScenes(ctx, split, opt);

  fs::create_directories(opt.out / "houses");
  fs::create_directories(opt.out / "anchors");
  SynthResult result;
  result.models_used = writeCadFolder(plans, opt);
  result.voxelizations = cache.voxelizations() + cores.voxelizations();

  // Houses, anchors (exact and each noise profile), splits, statistics.
  Json splits{{"format", "voxscene-splits"}, {"version", 1}, {"room_type", opt.room_type},
              {"seed", opt.seed}, {"train", Json::array()}, {"val", Json::array()}, {"test", Json::array()}};
  std::vector<AnchorScene> gt;
  std::map<std::string, std::vector<AnchorScene>> noisy;
  RuleStats rules;
  for (const auto& p : plans) {
    const std::string house_file = "houses/" + p.house_id + ".json";
    writeJsonFileAtomic(opt.out / house_file, houseJson(p));
    const std::string scene_id = p.house_id + "_" + p.room_instance;
    result.scenes.push_back({scene_id, house_file, p.split, static_cast<int>(p.objects.size()), p.attempts});
    result.candidates += p.candidates;
    result.rejected += p.rejected;
    splits[p.split].push_back(scene_id);
    const auto boxes = boxesOf(p);
    gt.push_back(anchorsOf(p, boxes));
    for (const auto& prof : profiles)
      noisy[prof.name].push_back(
          anchorsOf(p, applyNoise(boxes, prof, mixSeed(mixSeed(opt.seed, static_cast<std::uint64_t>(p.index)),
                                                        fnv1a64("noise/" + prof.name)))));
    rules.add(p);
    if (p.index < opt.ascii_views) result.ascii += shelf ? asciiFront(p) : asciiView(p);
  }
  rules.finish(result);

  writeJsonFileAtomic(opt.out / "holdout.json", Json{{"seed", opt.seed}, {"share", r6(opt.holdout_share)},
                                                     {"models", std::move(holdout)}});
  writeAnchors(opt.out / "anchors" / "gt.json", gt);
  for (const auto& prof : profiles) writeAnchors(opt.out / "anchors" / (prof.name + ".json"), noisy[prof.name]);
  Json stats = Json::object();
  for (const auto& [k, v] : result.stats) stats[k] = r6(v);
  writeJsonFileAtomic(opt.out / "synth.json",
                      Json{{"room_type", opt.room_type},
                           {"count", opt.count},
                           {"seed", opt.seed},
                           {"voxel_size", r6(s)},
                           {"future", opt.future.string()},
                           {"noise_profiles", profiles_path.string()},
                           {"holdout_share", r6(opt.holdout_share)},
                           {"val_share", r6(opt.val_share)},
                           {"test_share", r6(opt.test_share)},
                           {"stats", std::move(stats)}});
  writeJsonFileAtomic(opt.out / "splits.json", splits);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace voxscene
