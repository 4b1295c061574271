#include "voxscene/generate/generator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <numeric>
#include <optional>

#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/layout/box_solver.h"
#include "voxscene/scene/room_scene.h"
#include "voxscene/util/random.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene {

AnchorOrder parseAnchorOrder(const std::string& s, const std::string& where) {
  if (s == "given") return AnchorOrder::kGiven;
  if (s == "largest") return AnchorOrder::kLargestFirst;
  if (s == "random") return AnchorOrder::kRandom;
  throw ConfigError(where + ": '" + s + "' is not one of given, largest, random");
}

const char* toString(AnchorOrder o) {
  switch (o) {
    case AnchorOrder::kGiven:
      return "given";
    case AnchorOrder::kLargestFirst:
      return "largest";
    case AnchorOrder::kRandom:
      return "random";
  }
  return "?";
}

namespace {

// The structure of an anchor scene as a RoomScene without objects.
RoomScene structureScene(const AnchorScene& a) {
  RoomScene rs;
  rs.scene_id = a.scene_id;
  rs.room_type = a.room_type;
  rs.floor = a.floor.empty() ? a.floor : normalisePolygon(a.floor);
  rs.height = a.height;
  for (std::size_t i = 0; i < a.structure.size(); ++i) {
    const AnchorStructure& s = a.structure[i];
    if (s.mesh.empty())
      throw FormatError(a.scene_id + ": structure[" + std::to_string(i) + "] (" + s.category +
                        ") has no mesh to voxelise");
    SceneObject o;
    o.category = s.category;
    o.mesh_path = s.mesh;
    auto mesh = std::make_shared<Mesh>(readObj(s.mesh));
    o.transform = boxFitMatrix(mesh->bounds(), s.box);
    o.mesh = mesh;
    o.box = s.box;
    rs.structure.push_back(std::move(o));
  }
  return rs;
}

std::vector<std::size_t> generationOrder(const AnchorScene& a, AnchorOrder order, std::uint64_t seed) {
  std::vector<std::size_t> o(a.objects.size());
  std::iota(o.begin(), o.end(), 0);
  if (order == AnchorOrder::kLargestFirst) {
    std::stable_sort(o.begin(), o.end(),
                     [&](std::size_t x, std::size_t y) { return a.objects[x].volume() > a.objects[y].volume(); });
  } else if (order == AnchorOrder::kRandom) {
    Rng rng(seed);
    libstdcxx::shuffle(o.begin(), o.end(), rng);
  }
  return o;
}

// Calls f(ijk) for every voxel of `g` in the axis-aligned bounds of `box`.
template <class F>
void forEachVoxelAround(const InstanceGrid& g, const Box& box, F&& f) {
  const Lattice& L = g.lattice();
  Aabb bounds;
  for (const auto& c : box.corners()) bounds.add(c);
  const glm::ivec3 lo = glm::max(L.indexOf(bounds.lo), g.lo());
  const glm::ivec3 hi = glm::min(L.indexOf(bounds.hi), g.lo() + g.dims() - 1);
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) f(glm::ivec3(x, y, z));
}

struct WriteBack {
  std::vector<glm::ivec3> voxels;  // free G_o voxels the sample claims
  std::size_t inside = 0;          // ... of them inside the grown anchor box
};

// The G_o voxels whose nearest block voxel is τ = 2 and which are still free.
WriteBack collectWriteBack(const InstanceGrid& g, const Box& anchor, const std::vector<std::uint8_t>& state, int K,
                           const glm::vec3& grow) {
  WriteBack wb;
  const Lattice& L = g.lattice();
  const float s = L.voxel_size;
  Box block = anchor;
  block.size = glm::vec3(0.5f * K * s);
  forEachVoxelAround(g, block, [&](const glm::ivec3& ijk) {
    if (g.id(ijk) != InstanceGrid::kFree) return;
    const glm::vec3 local = anchor.toLocal(L.centre(ijk));
    const glm::ivec3 a = glm::ivec3(glm::floor(local / s + 0.5f * K));
    if (a.x < 0 || a.y < 0 || a.z < 0 || a.x >= K || a.y >= K || a.z >= K) return;
    if (state[(static_cast<std::size_t>(a.z) * K + a.y) * K + a.x] != kBlockTarget) return;
    wb.voxels.push_back(ijk);
    const glm::vec3 lim = anchor.size + grow;
    if (std::abs(local.x) <= lim.x && std::abs(local.y) <= lim.y && std::abs(local.z) <= lim.z) ++wb.inside;
  });
  return wb;
}

// The box of the written voxels in the anchor's yaw, as a mesh box. A solid voxel set
// (voxelizer: every voxel whose centre lies within the surface band b of the mesh)
// reaches b voxels beyond the surface, and its outermost centres lie on average half a
// voxel inside that: half extent = (centre span) / 2 - (b - 1/2) s. Without this the
// retrieved CAD models, scaled into the box, grow by about b s per side and collide
// and poke through walls.
Box voxelBoxAt(const std::vector<glm::ivec3>& voxels, const Lattice& L, const Box& anchor, float angle,
               float band_voxels) {
  Box frame = anchor;
  frame.angle = angle;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& v : voxels) {
    const glm::vec3 p = frame.toLocal(L.centre(v));
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const float s = L.voxel_size;
  Box b;
  b.angle = angle;
  b.size = glm::max((hi - lo) * 0.5f - (band_voxels - 0.5f) * s, glm::vec3(0.5f * s));
  b.position = frame.toWorld((lo + hi) * 0.5f);
  b.category = anchor.category;
  return b;
}

// The tighter of the boxes at the anchor's yaw and at that yaw snapped to the room's
// axes (when within 10°): objects against a wall are voxelised along the room's axes,
// and a box tilted by the anchor's few degrees of noise pokes its corners through the
// wall.
Box voxelBox(const std::vector<glm::ivec3>& voxels, const Lattice& L, const Box& anchor, float band_voxels) {
  Box best = voxelBoxAt(voxels, L, anchor, anchor.angle, band_voxels);
  const float quarter = static_cast<float>(M_PI / 2);
  const float snapped = std::round(anchor.angle / quarter) * quarter;
  if (std::abs(snapped - anchor.angle) < static_cast<float>(M_PI / 18) && snapped != anchor.angle) {
    const Box b = voxelBoxAt(voxels, L, anchor, wrapAngle(snapped), band_voxels);
    if (b.volume() < best.volume()) best = b;
  }
  return best;
}

// The height of what is under `p` below `below_y`: the top of the first occupied voxel
// (structure, such as a shelf board, or another object) in the column of `p` other than
// `self`, else the floor (y = 0) in a room; nullopt when nothing is there.
std::optional<float> supportHeight(const InstanceGrid& g, const glm::vec3& p, float below_y, std::int32_t self,
                                   bool room) {
  const float s = g.lattice().voxel_size;
  const int i = static_cast<int>(std::floor(p.x / s)), k = static_cast<int>(std::floor(p.z / s));
  for (int j = static_cast<int>(std::floor(below_y / s)); j >= g.lo().y; --j) {
    const std::int32_t id = g.id({i, j, k});
    if (id != InstanceGrid::kFree && id != self) return (j + 1) * s;
  }
  return room ? std::optional<float>(0.f) : std::nullopt;
}

// An anchor that rests on something (the floor, a board, another object) keeps its
// object resting on it: legs thinner than a voxel (tables, chairs) are often not
// generated, and the voxels of a board are structure, so the generated voxels start a
// voxel above it; a CAD model scaled into the box alone would float. The box then
// reaches down to the support under its centre.
void restOnSupport(Box& box, const Box& anchor, const InstanceGrid& g, std::int32_t self, bool room) {
  if (hangsFromCeiling(anchor.category)) return;  // whatever is below it is no support
  const float s = g.lattice().voxel_size;
  const float bottom = box.position.y - box.size.y, top = box.position.y + box.size.y;
  const auto support = supportHeight(g, box.position, bottom, self, room);
  if (!support || bottom <= *support || top <= *support) return;
  if (anchor.position.y - anchor.size.y > *support + 1.5f * s) return;  // the anchor hangs above it
  box.position.y = 0.5f * (top + *support);
  box.size.y = 0.5f * (top - *support);
}

// The free G_o voxels of an anchor's box as the voxelizer would make it (centres within
// the surface band of the box), and how many voxels that box has in all.
WriteBack anchorBoxVoxels(const InstanceGrid& g, const Box& anchor, float band_voxels, std::size_t* total) {
  WriteBack wb;
  const Lattice& L = g.lattice();
  const float b = band_voxels * L.voxel_size;
  Box grown = anchor;
  grown.size += glm::vec3(b);
  *total = 0;
  forEachVoxelAround(g, grown, [&](const glm::ivec3& ijk) {
    const glm::vec3 d = glm::max(glm::abs(anchor.toLocal(L.centre(ijk))) - anchor.size, glm::vec3(0.f));
    if (glm::length(d) > b) return;
    ++*total;
    if (g.id(ijk) != InstanceGrid::kFree) return;
    wb.voxels.push_back(ijk);
    ++wb.inside;
  });
  return wb;
}

}  // namespace

LdmGenerator::LdmGenerator(const LdmRun& run, std::optional<Sampler> sampler, int steps)
    : run_(run),
      sampler_(sampler.value_or(run.config.ldm.sampler)),
      steps_(steps > 0 ? steps : run.config.ldm.sample_steps) {}

ObjectSample LdmGenerator::sample(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                                  std::uint64_t seed) const {
  return sampleMany({SampleRequest{&block, target, &pending, seed}}).front();
}

ObjectSample AnchorBoxGenerator::sample(const LocalBlock&, const ClassBox&, const std::vector<ClassBox>&,
                                        std::uint64_t) const {
  throw Error("generator anchor-box draws no sample (generateScene places every object in its anchor's box)");
}

namespace {

// The scene's vocabulary must be the model's (the class channels index it), and every
// anchor's category one of its classes. Returns the room type's classes.
std::vector<std::string> checkVocabulary(const AnchorScene& scene, const ObjectGenerator& model,
                                         const LdmClasses& classes) {
  const ClassTable table = ClassTable::load(scene.room_type);
  const std::vector<std::string> vocab = table.classes();
  std::vector<std::string> with_structure = vocab;
  with_structure.push_back(kStructureClass);
  if (with_structure != model.classNames())
    throw ConfigError(scene.scene_id + ": room type '" + scene.room_type + "' has " + std::to_string(vocab.size()) +
                      " classes, the model was trained on another vocabulary (" +
                      std::to_string(classes.objectClasses()) + " classes): a model of another room type?");
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (classes.classOf(scene.objects[i].category) < 0)
      throw FormatError(scene.scene_id + ": objects[" + std::to_string(i) + "]: category '" +
                        scene.objects[i].category + "' is not a class of the model");
  return vocab;
}

// The anchors generation conditions on: the file's, moved back inside the floor (the
// box solver's bounds step) unless pull_inside is off.
AnchorScene anchorsInside(const AnchorScene& scene, const RoomScene& rs, const GenerateOptions& opt) {
  AnchorScene inside = scene;
  if (opt.pull_inside) {
    if (const int moved = pullInsideBounds(inside, {}, glm::radians(opt.pull_square_deg)))
      spdlog::info("{}: {} anchor(s) moved back inside the {}", scene.scene_id, moved,
                   scene.room_type == "shelf" ? "shelf" : "floor");
  } else if (!rs.floor.empty()) {
    // Anchors whose centre is outside the floor: generated anyway (with a warning).
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Box& b = scene.objects[i];
      if (!pointInPolygon(rs.floor, glm::vec2(b.position.x, b.position.z)))
        spdlog::warn("{}: objects[{}] ({}): anchor centre outside the floor", scene.scene_id, i, b.category);
    }
  }
  return inside;
}

// The fallback's shifts of an anchor, by whole voxels: within E, nearest first; then, on
// a shelf, within the item's own size, up but not down (an anchor cut by a board deeper
// than E goes onto it; under it, it would hang in the air). In a room no further than E:
// a box on top of another is a planner's duplicate, not an object to put a bed's length
// away.
std::vector<glm::vec3> fallbackShifts(const Box& a, const glm::ivec3& E, float s, bool shelf) {
  const glm::ivec3 r = shelf ? glm::max(E, glm::ivec3(glm::ceil(2.f * a.size / s - 1e-4f))) : E;
  std::vector<glm::ivec3> near, far;
  for (int z = -r.z; z <= r.z; ++z)
    for (int y = -r.y; y <= r.y; ++y)
      for (int x = -r.x; x <= r.x; ++x) {
        const glm::ivec3 d(x, y, z);
        if (glm::all(glm::lessThanEqual(glm::abs(d), E)))
          near.push_back(d);
        else if (d.y >= -E.y)
          far.push_back(d);
      }
  auto nearest = [](const glm::ivec3& u, const glm::ivec3& v) {
    return u.x * u.x + u.y * u.y + u.z * u.z < v.x * v.x + v.y * v.y + v.z * v.z;
  };
  std::stable_sort(near.begin(), near.end(), nearest);
  std::stable_sort(far.begin(), far.end(), nearest);
  near.insert(near.end(), far.begin(), far.end());
  std::vector<glm::vec3> out;
  for (const glm::ivec3& d : near) out.push_back(glm::vec3(d) * s);
  return out;
}

// One scene's generation, an object at a time, in phases so that several scenes can
// go in lockstep and share the model's batches (generateScenes): begin() an object, its
// draws (nextDraw() / take(), the rejection policy), finish() it (the fallback, else
// empty or rejected). G_o, the result and the counts are in `out`.
class SceneGeneration {
 public:
  SceneGeneration(const AnchorScene& scene, const ObjectGenerator& model, const GenerateOptions& opt);

  std::size_t objects() const { return order_.size(); }
  // Starts the n-th object of the generation order: its conditions (the G_o block at its
  // anchor, the later anchors pending).
  void begin(std::size_t n);
  // The draw the current object wants next, if any (it is not placed and has draws left).
  std::optional<SampleRequest> nextDraw() const;
  // The model's sample for that draw: placed when accepted, else the reason kept.
  void take(const ObjectSample& sample);
  // The fallback for an object no draw placed, else its status; the counts.
  void finish();
  // The dropped anchors listed, the time; the scene's result.
  GeneratedScene done(double seconds);

 private:
  // Writes the object's voxels into G_o and gives it its box (`at`: the anchor, or the
  // shift of it the fallback found free).
  void claim(const WriteBack& wb, const Box& at);
  // The anchor's box where at least half of it is free, else the nearest shift of it
  // (fallbackShifts) that is.
  bool fallback();

  const AnchorScene& scene_;
  const ObjectGenerator& model_;
  const GenerateOptions& opt_;
  LdmClasses classes_;
  ProjectConfig cfg_;  // the model's, at its voxel size
  AnchorScene inside_;  // the anchors generated at (anchorsInside)
  GeneratedScene out_;
  std::uint64_t scene_seed_ = 0;
  LocalBlockOptions block_options_;
  glm::vec3 grow_{0.f};  // the acceptance box's growth: E plus the surface band
  std::vector<std::size_t> order_;
  // The current object.
  std::size_t k_ = 0;
  ClassBox target_;
  std::vector<ClassBox> pending_;
  LocalBlock block_;
  int attempt_ = 0, draws_ = 0;
  std::string reason_;
  bool placed_ = false, was_empty_ = true;  // was_empty: the last draw left no free voxel
};

SceneGeneration::SceneGeneration(const AnchorScene& scene, const ObjectGenerator& model, const GenerateOptions& opt)
    : scene_(scene), model_(model), opt_(opt) {
  classes_.names = model.classNames();
  const std::vector<std::string> vocab = checkVocabulary(scene, model, classes_);
  cfg_ = model.config();
  const float s = model.voxelSize();
  cfg_.voxel.voxel_size = s;
  const RoomScene rs = structureScene(scene);
  Aabb extra;
  if (scene.floor.empty())
    for (const Box& b : scene.objects)
      for (const auto& c : b.corners()) extra.add(c);
  out_.grid = std::move(voxelizeRoom(rs, cfg_.voxel, vocab, 1, &extra).grid);
  inside_ = anchorsInside(scene, rs, opt);
  ResultScene& r = out_.result;
  r.scene_id = scene.scene_id;
  r.room_type = scene.room_type;
  r.voxel_size = s;
  r.floor = scene.floor;
  r.height = scene.height;
  for (const auto& st : scene.structure) r.structure.push_back(ResultStructure{st.box, st.mesh});
  r.objects.resize(scene.objects.size());
  scene_seed_ = splitmix64(opt.seed ^ libstdcxx::stringHash(scene.scene_id));
  block_options_.size = model.blockSize();
  block_options_.sdf_truncation = cfg_.block.sdf_truncation;
  // The acceptance box: the anchor grown by E (the shift the model was trained to
  // correct) plus the surface band b (true object voxels reach b voxels beyond the
  // mesh box: without it thin objects, ceiling lamps above all, fail by one voxel).
  grow_ = (glm::vec3(cfg_.block.shift_extent) + cfg_.voxel.surface_band) * s;
  order_ = generationOrder(scene, opt.order, scene_seed_);
  draws_ = model.samples() ? std::max(1, opt.attempts) : 0;
}

void SceneGeneration::begin(std::size_t n) {
  k_ = order_[n];
  const Box& anchor = inside_.objects[k_];
  ResultObject& ro = out_.result.objects[k_];
  ro.index = static_cast<int>(k_);
  ro.category = anchor.category;
  ro.anchor = scene_.objects[k_];
  if (anchor.position != ro.anchor.position || anchor.angle != ro.anchor.angle) ro.anchor_inside = anchor;
  pending_.clear();
  for (std::size_t m = n + 1; m < order_.size(); ++m) {
    const Box& p = inside_.objects[order_[m]];
    pending_.push_back(ClassBox{p, classes_.classOf(p.category)});
  }
  target_ = ClassBox{anchor, classes_.classOf(anchor.category)};
  block_ = extractLocalBlock(out_.grid, anchor, static_cast<int>(k_), block_options_);
  reason_ = model_.samples() ? "" : "no model: generator anchor-box";
  attempt_ = 0;
  placed_ = false;
  was_empty_ = true;
}

std::optional<SampleRequest> SceneGeneration::nextDraw() const {
  if (placed_ || attempt_ >= draws_) return std::nullopt;
  const std::uint64_t seed = splitmix64(scene_seed_ + 1000003ull * (k_ + 1) + static_cast<std::uint64_t>(attempt_));
  return SampleRequest{&block_, target_, &pending_, seed};
}

void SceneGeneration::take(const ObjectSample& sm) {
  const Box& anchor = inside_.objects[k_];
  const WriteBack wb = collectWriteBack(out_.grid, anchor, sm.state, model_.blockSize(), grow_);
  if (attempt_ > 0) ++out_.resampled;
  ++attempt_;
  was_empty_ = wb.voxels.empty();
  if (wb.voxels.empty()) {
    reason_ = "no free voxel generated (" + std::to_string(sm.target_voxels) + " target voxels sampled, " +
              std::to_string(attempt_) + " draws)";
    return;
  }
  const double share = static_cast<double>(wb.inside) / wb.voxels.size();
  if (share < opt_.min_inside) {
    reason_ = "far from its anchor: " + std::to_string(static_cast<int>(100 * share)) +
              "% of its voxels inside the anchor box grown by 2E and the band (needs " +
              std::to_string(static_cast<int>(100 * opt_.min_inside)) + "%), " + std::to_string(attempt_) + " draws";
    return;
  }
  claim(wb, anchor);
  placed_ = true;
}

void SceneGeneration::claim(const WriteBack& wb, const Box& at) {
  InstanceGrid& g = out_.grid;
  ResultObject& ro = out_.result.objects[k_];
  const auto cls = static_cast<std::int16_t>(target_.cls);
  for (const auto& v : wb.voxels) g.set(v, static_cast<std::int32_t>(k_ + 1), cls);
  ro.status = ResultStatus::kPlaced;
  ro.voxels = wb.voxels.size();
  ro.box = voxelBox(wb.voxels, g.lattice(), at, cfg_.voxel.surface_band);
  restOnSupport(*ro.box, at, g, static_cast<std::int32_t>(k_ + 1), !scene_.floor.empty());
}

bool SceneGeneration::fallback() {
  const Box& anchor = inside_.objects[k_];
  ResultObject& ro = out_.result.objects[k_];
  const std::vector<glm::vec3> shifts =
      fallbackShifts(anchor, cfg_.block.shift_extent, model_.voxelSize(), scene_.room_type == "shelf");
  for (std::size_t d = 0; d < shifts.size(); ++d) {
    Box at = anchor;
    at.position += shifts[d];
    std::size_t total = 0;
    const WriteBack wb = anchorBoxVoxels(out_.grid, at, cfg_.voxel.surface_band, &total);
    if (wb.voxels.empty() || 2 * wb.voxels.size() < total) continue;
    claim(wb, at);
    const glm::vec3& m = shifts[d];
    ro.reason = (d == 0 ? std::string("placed in its anchor's box")
                        : fmt::format("placed in its anchor's box moved by ({:.3f}, {:.3f}, {:.3f}) m", m.x, m.y, m.z)) +
                (model_.samples() ? " after the model's draws failed (" + reason_ + ")" : " (" + reason_ + ")");
    ++out_.from_anchor;
    spdlog::log(model_.samples() ? spdlog::level::info : spdlog::level::debug, "{}: object {} ({}) {}",
                scene_.scene_id, k_, anchor.category, ro.reason);
    return true;
  }
  return false;
}

void SceneGeneration::finish() {
  if (placed_ || ((opt_.anchor_fallback || !model_.samples()) && fallback())) {
    ++out_.placed;
    return;
  }
  ResultObject& ro = out_.result.objects[k_];
  ro.status = was_empty_ ? ResultStatus::kEmpty : ResultStatus::kRejected;
  ro.reason = model_.samples() ? reason_ : "its anchor's box and each shift of it are mostly taken (" + reason_ + ")";
  ro.voxels = 0;
  (was_empty_ ? out_.empty : out_.rejected) += 1;
  spdlog::warn("{}: object {} ({}) {}: {}", scene_.scene_id, k_, ro.category, toString(ro.status), reason_);
}

GeneratedScene SceneGeneration::done(double seconds) {
  // Objects of the planner's file that are no class: listed, never generated.
  ResultScene& r = out_.result;
  for (const DroppedAnchor& d : scene_.dropped) {
    ResultObject ro;
    ro.index = static_cast<int>(r.objects.size());
    ro.category = d.name;
    ro.anchor = d.box;
    ro.status = ResultStatus::kRejected;
    ro.reason = d.reason;
    ro.voxels = 0;
    r.objects.push_back(std::move(ro));
    ++out_.rejected;
    ++out_.dropped;
  }
  out_.seconds = seconds;
  return std::move(out_);
}

}  // namespace

std::vector<ObjectSample> ObjectGenerator::sampleMany(const std::vector<SampleRequest>& requests) const {
  std::vector<ObjectSample> out;
  for (const SampleRequest& r : requests) out.push_back(sample(*r.block, r.target, *r.pending, r.seed));
  return out;
}

std::vector<ObjectSample> LdmGenerator::sampleMany(const std::vector<SampleRequest>& requests) const {
  // Everything already in G_o is generated or structure.
  std::vector<ObjectRequest> rq;
  for (const SampleRequest& r : requests)
    rq.push_back(run_.request(
        *r.block, r.target, *r.pending, [](std::int32_t) { return true; }, r.seed));
  return run_.sampleObjects(rq, sampler_, steps_);
}

std::vector<GeneratedScene> generateScenes(const std::vector<const AnchorScene*>& scenes, const ObjectGenerator& model,
                                           const GenerateOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<SceneGeneration>> gens;
  std::size_t most = 0;
  for (const AnchorScene* s : scenes) {
    gens.push_back(std::make_unique<SceneGeneration>(*s, model, opt));
    most = std::max(most, gens.back()->objects());
  }
  // The n-th object of every scene at once: each round of draws is one batch.
  for (std::size_t n = 0; n < most; ++n) {
    std::vector<SceneGeneration*> now;
    for (auto& g : gens)
      if (n < g->objects()) {
        g->begin(n);
        now.push_back(g.get());
      }
    while (true) {
      std::vector<SceneGeneration*> asking;
      std::vector<SampleRequest> requests;
      for (SceneGeneration* g : now)
        if (auto r = g->nextDraw()) {
          asking.push_back(g);
          requests.push_back(*r);
        }
      if (requests.empty()) break;
      const std::vector<ObjectSample> samples = model.sampleMany(requests);
      for (std::size_t i = 0; i < asking.size(); ++i) asking[i]->take(samples[i]);
    }
    for (SceneGeneration* g : now) g->finish();
  }
  // Each scene waited for the whole group: its latency is the group's time.
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<GeneratedScene> out;
  for (auto& g : gens) out.push_back(g->done(seconds));
  return out;
}

GeneratedScene generateScene(const AnchorScene& scene, const ObjectGenerator& model, const GenerateOptions& opt) {
  return std::move(generateScenes({&scene}, model, opt).front());
}

}  // namespace voxscene
