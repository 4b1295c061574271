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
// Rejection policy: a sample that leaves no free voxel ("empty") or whose voxels lie
// mostly outside the anchor box grown by 2E ("far from its anchor") is drawn again
// with the next seed, up to `attempts` draws; then the object is marked empty or
// rejected with the reason, and nothing of it is written.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voxscene/io/anchors.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/model/ldm_sampling.h"
#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

enum class AnchorOrder { kGiven, kLargestFirst, kRandom };
// "given" | "largest" | "random"; ConfigError otherwise.
AnchorOrder parseAnchorOrder(const std::string& s);
const char* toString(AnchorOrder o);

struct GenerateOptions {
  AnchorOrder order = AnchorOrder::kLargestFirst;
  int attempts = 3;            // draws per object before it is marked empty / rejected
  float min_inside = 0.5f;     // share of an object's voxels inside its grown anchor box
  std::string sampler;         // "": the run's ldm.sampler
  int steps = 0;               // 0: the run's ldm.sample_steps
  std::uint64_t seed = 0;
};

struct GeneratedScene {
  ResultScene result;          // objects.json content (no assets yet)
  InstanceGrid grid;           // layout: 0 free, -1 structure, index + 1
  int placed = 0, empty = 0, rejected = 0, resampled = 0;
  double seconds = 0;
};

// Throws FormatError naming the scene and object for categories outside the model's
// vocabulary, ConfigError when the scene's room type has another vocabulary.
GeneratedScene generateScene(const AnchorScene& scene, const LdmRun& run, const GenerateOptions& opt);

// Writes objects.json, layout.vdb and topdown.png into `dir` (FORMATS.md §5), through a
// temporary sibling folder renamed into place: a reader never sees half a result, and
// an existing `dir` is replaced only once the new one is complete.
void writeGeneratedScene(const GeneratedScene& g, const std::filesystem::path& dir);

}  // namespace voxscene
