// Internals of `synth` shared by its .cpp files: model pools, the voxel world that
// checks shelf items, the contact world that checks room furniture, and the scene plan
// the writer turns into files.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/box.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/io/future_db.h"
#include "voxscene/util/random.h"
#include "voxscene/voxel/dense_grid.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene::synth {

struct ModelEntry {
  std::string id;
  std::string cls;
  Aabb bounds;  // raw frame
  bool held_out = false;
  glm::vec3 half() const { return 0.5f * bounds.extent(); }
};

// The models of each class (input file order), with the seeded hold-out.
class ModelPool {
 public:
  std::map<std::string, std::vector<ModelEntry>> by_class;
  bool has(const std::string& cls) const;
  // A model of `cls` that passes `fits` (nullptr when none). Train/val scenes never see
  // held-out models; test scenes take a held-out one half of the time when one fits.
  template <class F>
  const ModelEntry* pick(const std::string& cls, Rng& rng, bool test_split, F fits) const {
    auto it = by_class.find(cls);
    if (it == by_class.end()) return nullptr;
    std::vector<const ModelEntry*> seen, held;
    for (const auto& m : it->second)
      if (fits(m)) (m.held_out ? held : seen).push_back(&m);
    const bool take_held = test_split && !held.empty() && (seen.empty() || chance(rng, 0.5));
    const auto& from = take_held ? held : seen;
    if (from.empty()) return nullptr;
    return from[static_cast<std::size_t>(uniformIntMod(rng, 0, static_cast<int>(from.size()) - 1))];
  }
  const ModelEntry* pick(const std::string& cls, Rng& rng, bool test_split) const {
    return pick(cls, rng, test_split, [](const ModelEntry&) { return true; });
  }
};

// Quarter turns about +Y: k = 0..3 is yaw 0, pi/2, -pi, -pi/2 (docs/formats.md §1).
float quarterAngle(int k);
glm::vec2 rotateQuarter(int k, glm::vec2 xz);
glm::mat4 quarterMatrix(int k);

// One placed model: raw vertices -> room frame = translate(pos) * R(angle) (scale 1).
struct Placement {
  const ModelEntry* model = nullptr;  // null for generated models (see Plan::generated)
  std::string model_id, cls;
  int k = 0;                // quarter turns
  glm::vec3 pos{0.f};       // 3D-FRONT `pos`, room frame, x/z snapped to the lattice of the
                            // check (rooms: the contact world's; shelves: the voxel world's)
  Box box;                  // the ATISS box the reader will compute
  float support_y = -1.f;   // shelf items: the board top they rest on
};

Box placementBox(const Aabb& raw, int k, const glm::vec3& pos, const std::string& cls);

// Voxelisations of (model, quarter turn, pos.y residue) at pos.x = pos.z = 0, shared by
// every scene: a placement at x/z lattice multiples is the cached grid shifted. With
// `erode` > 0 each grid loses that many outer layers (6-neighbourhood): the cores the
// contact world compares. With `turn`, turns k = 1..3 are the k = 0 grid turned (the
// lattice's origin is a voxel corner, so a quarter turn maps voxels onto voxels; the
// voxeliser's rules are the same along every axis): one voxelisation a model and
// residue, which is what makes 1 cm grids affordable.
class VoxelCache {
 public:
  VoxelCache(const FutureDatabase& db, float voxel_size, VoxelizeOptions opt, int erode = 0, bool turn = false)
      : db_(db), s_(voxel_size), opt_(opt), erode_(erode), turn_(turn) {}
  // The grid of `mesh` under quarterMatrix(k) translated by (0, y_residue, 0).
  std::shared_ptr<const OccupancyGrid> get(const std::string& key, const Mesh& mesh, int k, std::int64_t residue_q);
  std::shared_ptr<const OccupancyGrid> get(const std::string& model_id, int k, std::int64_t residue_q);
  float voxelSize() const { return s_; }
  int voxelizations() const;

 private:
  const FutureDatabase& db_;
  float s_;
  VoxelizeOptions opt_;
  int erode_ = 0;
  bool turn_ = false;
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, int, std::int64_t>, std::shared_ptr<const OccupancyGrid>> cache_;
};

// `g` turned by k quarter turns about +Y through the lattice origin (as quarterMatrix).
OccupancyGrid turnGrid(const OccupancyGrid& g, int k);

// pos.y = j * s + residue_q * 1e-5: the split used as cache key.
void splitHeight(float y, float s, int& j, std::int64_t& residue_q);

// The scene's voxels: 0 free, -1 structure (outside the floor, fixed geometry), i > 0
// object i. Valid lattice y are [0, top]; the floor plane y = 0 is the lattice's.
class VoxelWorld {
 public:
  VoxelWorld(float voxel_size, const Polygon2& floor, int top);
  float voxelSize() const { return s_; }
  // Marks the voxels of a structure grid (lattice origin 0) as -1.
  void addStructure(const OccupancyGrid& occ);
  // True when every voxel of `occ` shifted by `shift` with lattice y >= 0 lies in the
  // room, below the top, on free voxels; structure voxels with lattice y <= contact_y
  // are allowed (the board under a shelf item).
  bool fits(const OccupancyGrid& occ, glm::ivec3 shift, int contact_y = -1) const;
  void add(const OccupancyGrid& occ, glm::ivec3 shift, int id);

 private:
  float s_;
  DenseGrid<std::int32_t> ids_;
};

// The acceptance test of room furniture, fine enough for furniture to stand flush as in
// real rooms (a nightstand touching the bed, wardrobes side by side, a chair's seat under
// the table top). Two objects collide when their boxes overlap by more than `tolerance`
// on every axis and, then, the eroded solids of their meshes (VoxelCache with erode 1
// at a fine pitch) share a voxel. The solid's surface band reaches 0.87 voxel out of
// the mesh and the erosion pulls it one voxel in, so meshes that touch pass and meshes
// that interpenetrate by more than 1.3 voxels never do. Placements are at x/z multiples
// of the pitch (the cached grids shifted).
class ContactWorld {
 public:
  struct Item {
    const ModelEntry* model = nullptr;
    int k = 0;
    glm::ivec3 shift{0};  // pos = shift * pitch (+ the y residue)
    std::int64_t residue_q = 0;
    Aabb box;             // room frame
  };
  ContactWorld(VoxelCache& cores, float tolerance) : cores_(cores), tolerance_(tolerance) {}
  float pitch() const { return cores_.voxelSize(); }
  bool fits(const Item& item) const;
  void add(const Item& item) { items_.push_back(item); }

 private:
  VoxelCache& cores_;
  float tolerance_;
  std::vector<Item> items_;
};

// True when the x/z footprint of `box` lies in the floor: its corners inside and no
// edge of the outline through it (an L-shaped room's inner corner).
bool footprintInFloor(const Polygon2& floor, const Aabb& box);

// A scene ready to be written.
struct Plan {
  int index = 0;
  std::string split;
  std::string house_id, room_instance, raw_type, room_type;
  Polygon2 floor;  // room frame, CCW
  float height = 2.8f;
  glm::vec3 house_offset{0.f};  // room frame -> house frame
  std::vector<Placement> structure, objects;
  // Generated models (parametric shelves): model id -> mesh (raw frame).
  std::vector<std::pair<std::string, std::shared_ptr<const Mesh>>> generated;
  int attempts = 0;
  long long candidates = 0, rejected = 0;
};

// Everything a layout needs.
struct LayoutContext {
  const ModelPool& pool;
  VoxelCache& cache;
  const FutureDatabase& db;
  float voxel_size;
  std::uint64_t seed;
  VoxelCache* cores = nullptr;  // rooms: the contact world's eroded fine solids
};

// One attempt at a layout; false when the rules could not be met (the caller retries).
bool layoutRoom(const LayoutContext& ctx, Rng& rng, Plan& plan);
bool layoutShelf(const LayoutContext& ctx, Rng& rng, Plan& plan);

// Character maps of a plan: rooms seen from above (0.15 m a cell), shelves from the front
// (0.03 m a cell); ascii_view.cpp says what each character is.
std::string asciiView(const Plan& plan);
std::string asciiFront(const Plan& plan);

}  // namespace voxscene::synth
