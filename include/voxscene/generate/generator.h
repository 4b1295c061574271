// Sequential anchor-conditioned generation (Method, Part 2 of the pipeline): the loop
// of `voxscene generate` for one scene.
//
// G_o starts as the structure (rooms: everything outside the floor polygon up to the
// height; shelves: the voxelised structure meshes). Then, anchor by anchor in the
// chosen order: the local block at the anchor (canonical frame, no perturbation), the
// conditions from the current G_o (generated objects and structure) and the anchors
// still pending, one LDM sample decoded by the VQ-VAE, and the τ = 2 voxels written
// back into the free voxels of G_o only. Write-back is hole-free under any yaw: every
// G_o voxel inside the block's footprint takes the state of the block voxel nearest
// to its centre (the inverse of the block's nearest-neighbour sampling).
// Previously placed geometry is never modified, so no voxel is shared by two objects.
//
// Anchors poking out of the floor (out of a shelf's structure box) are first moved
// back inside (pull_inside), as no object can stand there.
//
// Rejection policy: a sample that leaves no free voxel ("empty") or whose voxels lie
// mostly outside the anchor box grown by 2E and the surface band ("far from its
// anchor") is drawn again
// with the next seed, up to `attempts` draws; then (anchor_fallback) the object takes
// its anchor's box where that is mostly free (or the nearest shift of it by at most E
// voxels that is), else it is marked empty or rejected with the reason, and nothing of
// it is written.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "voxscene/io/anchors.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/model/ldm_sampling.h"
#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

enum class AnchorOrder { kGiven, kLargestFirst, kRandom };
// "given" | "largest" | "random"; ConfigError otherwise.
AnchorOrder parseAnchorOrder(const std::string& s, const std::string& where = "order");
const char* toString(AnchorOrder o);

struct GenerateOptions {
  AnchorOrder order = AnchorOrder::kLargestFirst;
  int attempts = 3;            // draws per object before it is marked empty / rejected
  float min_inside = 0.5f;     // share of an object's voxels inside its grown anchor box (E + band per side)
  // An object the model leaves empty or rejected after `attempts` draws takes the free
  // voxels of its anchor's box (the voxelizer's surface band included) when at least
  // half of them are free, else of the nearest shift of that box by whole voxels, at
  // most E (block.shift_extent) per axis, that is, on a shelf else of the nearest within
  // the item's own size (an anchor cut by a board): placed, with the reason saying so.
  bool anchor_fallback = true;
  // Anchors outside the floor (shelf items outside their structure's box) are moved back
  // inside first (the box solver's bounds step, pullInsideBounds) and generated there;
  // the result keeps the file's anchor and records the moved one (anchor_inside).
  bool pull_inside = true;
  // An anchor outside whose yaw is this close to squaring it with a wall is squared
  // when it is pulled inside: see pullInsideBounds.
  float pull_square_deg = 10.f;
  std::uint64_t seed = 0;
};

struct GeneratedScene {
  ResultScene result;          // objects.json content (no assets yet)
  InstanceGrid grid;           // layout: 0 free, -1 structure, index + 1
  int placed = 0, empty = 0, rejected = 0, resampled = 0;
  int from_anchor = 0;         // placed in the anchor's box (anchor_fallback)
  int dropped = 0;             // AnchorScene::dropped, listed as rejected (in `rejected` too)
  double seconds = 0;
};

// One draw asked of a model: the G_o block at the target's anchor, the target, the
// pending anchors, the seed (the pointers live as long as the call).
struct SampleRequest {
  const LocalBlock* block;
  ClassBox target;
  const std::vector<ClassBox>* pending;
  std::uint64_t seed;
};

// What the loop needs from a model: its lattice and vocabulary, and one sample of the
// object at `target` given the current G_o block (in the anchor frame, shift 0) and
// the pending anchors. LdmGenerator is the real one; tests substitute their own.
// Thread-safety: generateScene calls one generator from one thread; LdmGenerator is as
// thread-safe as its LdmRun (one per thread).
class ObjectGenerator {
 public:
  virtual ~ObjectGenerator() = default;
  virtual const std::vector<std::string>& classNames() const = 0;  // object classes, then "structure"
  virtual float voxelSize() const = 0;
  virtual int blockSize() const = 0;
  virtual const ProjectConfig& config() const = 0;  // voxel, block (E, T) sections
  virtual ObjectSample sample(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                              std::uint64_t seed) const = 0;
  // Several draws at once, each as sample() would give it (seeded per request): one
  // batch through the model where it can (LdmGenerator), else one by one.
  virtual std::vector<ObjectSample> sampleMany(const std::vector<SampleRequest>& requests) const;
  // false: nothing is drawn; every object takes its anchor's box as the fallback places it.
  virtual bool samples() const { return true; }
};

// No model (`generate --generator anchor-box`): every object takes its anchor's box,
// rasterised and placed exactly as the anchor fallback does (the box where half of it is
// free, else its nearest free shift), with `model`'s lattice, vocabulary and config, so
// that everything after generation runs unchanged. The no-model row of the results:
// what the pipeline makes of the planner's boxes alone.
class AnchorBoxGenerator : public ObjectGenerator {
 public:
  explicit AnchorBoxGenerator(const ObjectGenerator& model) : model_(model) {}
  const std::vector<std::string>& classNames() const override { return model_.classNames(); }
  float voxelSize() const override { return model_.voxelSize(); }
  int blockSize() const override { return model_.blockSize(); }
  const ProjectConfig& config() const override { return model_.config(); }
  ObjectSample sample(const LocalBlock&, const ClassBox&, const std::vector<ClassBox>&, std::uint64_t) const override;
  bool samples() const override { return false; }

 private:
  const ObjectGenerator& model_;
};

// A trained LDM run as an ObjectGenerator (sampler/steps: none / 0 = the run's config).
class LdmGenerator : public ObjectGenerator {
 public:
  LdmGenerator(const LdmRun& run, std::optional<Sampler> sampler = std::nullopt, int steps = 0);
  const std::vector<std::string>& classNames() const override { return run_.class_names; }
  float voxelSize() const override { return run_.voxel_size; }
  int blockSize() const override { return run_.block_size; }
  const ProjectConfig& config() const override { return run_.config; }
  ObjectSample sample(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                      std::uint64_t seed) const override;
  std::vector<ObjectSample> sampleMany(const std::vector<SampleRequest>& requests) const override;

 private:
  const LdmRun& run_;
  Sampler sampler_;
  int steps_;
};

// Throws FormatError naming the scene and object for categories outside the model's
// vocabulary, ConfigError when the scene's room type has another vocabulary.
GeneratedScene generateScene(const AnchorScene& scene, const ObjectGenerator& model, const GenerateOptions& opt);
// Several scenes in lockstep: the k-th object of each is drawn in one batch
// (ObjectGenerator::sampleMany), the same draws with the same seeds as one by one, so
// each result is generateScene's (up to the float rounding of a batched convolution).
// Each scene's `seconds` is the group's time (its latency).
std::vector<GeneratedScene> generateScenes(const std::vector<const AnchorScene*>& scenes, const ObjectGenerator& model,
                                           const GenerateOptions& opt);

}  // namespace voxscene
