// Configs are plain structs with in-class defaults. Each lists its fields once in
// `visit`, which drives reading (unknown keys are errors), writing the resolved config
// beside outputs, and printing. Precedence: defaults < config file < flags.
#pragma once

#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "voxscene/io/json_fwd.h"

namespace voxscene {

// The global grid G_o and the voxeliser (Appendix A.1).
struct VoxelConfig {
  float voxel_size = 0.075f;   // s_v, metres
  // Surface band b, voxel units: a voxel is surface when its centre lies within b of a
  // triangle. sqrt(3)/2 covers every voxel a triangle passes through, so thin parts
  // (legs, boards) never break apart; openings narrower than 2b get closed.
  float surface_band = 0.87f;
  bool parity = true;          // Embree ray parity rescues interiors of open shells
  bool hole_fill = true;       // cavities not reachable from outside become solid
  float default_room_height = 2.8f;  // metres, where the scene states none

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size);
    v("surface_band", surface_band);
    v("parity", parity);
    v("hole_fill", hole_fill);
    v("default_room_height", default_room_height);
  }
  void validate(const std::string& where) const;
};

// The local block G_l and the anchor shift (Method, Training Policy).
struct BlockConfig {
  int size = 32;                        // K: the block is K^3 voxels
  glm::ivec3 shift_extent{2, 0, 2};     // E, voxels per axis
  // T: the target SDF of a block is truncated to ±T voxels. 4 = the VQ-VAE's
  // downsampling factor, so every latent cell next to the surface sees unsaturated
  // values; the rest of the block carries no geometry signal.
  int sdf_truncation = 4;

  template <class V>
  void visit(V& v) {
    v("size", size);
    v("shift_extent", shift_extent);
    v("sdf_truncation", sdf_truncation);
  }
  void validate(const std::string& where) const;
};

// CAD retrieval (Method: "Anisotropy Asset Retrieval", "Style Clustering").
// The pitch of the paper's evaluation lattice s_e, metres: 2 cm in rooms, 1.2 cm on
// shelves. `evaluate` scores at it, and the settle checks collisions at it, so that what
// the settle clears is what the metrics see.
inline float evaluationPitch(bool shelf) { return shelf ? 0.012f : 0.02f; }

struct RetrieveConfig {
  // K_A: assets (and queries) are compared in the unit cube at K_A^3. The paper's
  // K_A is unstated; 32 resolves legs and backrests of the 3D-FRONT classes and
  // keeps an asset's distance grid at 64 KB. Part of the asset index's key.
  int asset_resolution = 32;
  // Gaussian tolerance of the Soft Chamfer Score, K_A voxels: one voxel forgives the
  // discretisation noise of the generated voxels without blurring shapes together.
  float sigma = 1.0f;
  // t_a: a candidate is discarded when the per-axis scale factors that fit it to the
  // box differ by more than this factor (max_a f_a / min_a f_a, f_a = box / asset
  // half extent; uniform scaling is free). 1.5 allows a chair 22 % wider and 18 %
  // lower than its model before it is rejected as visibly stretched.
  float anisotropy_threshold = 1.5f;
  float style_iou = 0.3f;         // t_IoU (paper, 3D-FRONT)
  float style_size_ratio = 1.1f;  // t_s: axis-wise size ratio of two instances (paper)
  int top_k = 5;                  // ranked candidates kept per object (for later choosers)

  template <class V>
  void visit(V& v) {
    v("asset_resolution", asset_resolution);
    v("sigma", sigma);
    v("anisotropy_threshold", anisotropy_threshold);
    v("style_iou", style_iou);
    v("style_size_ratio", style_size_ratio);
    v("top_k", top_k);
  }
  void validate(const std::string& where) const;
};

// The VQ-VAE of the local blocks (Method, "Latent Space Compression"; equation (1)).
// Small CPU defaults; the paper states neither codebook size nor widths.
struct VqvaeConfig {
  int codebook_size = 256;       // M, codes
  int code_dim = 8;              // D, channels of a latent cell
  int base_channels = 32;        // C: encoder C at K, 2C at K/2 and K/4; decoder mirrors
  float commitment = 0.25f;      // beta of the commitment loss
  float ema_decay = 0.99f;       // EMA codebook updates (no codebook gradient)
  // A code whose EMA assignment count falls below this (assignments per step) is
  // restarted at a random encoder output of the batch, so codes never stay dead.
  float dead_code_threshold = 0.03f;
  float sdf_weight = 1.0f;       // weight of the auxiliary SDF L1 term (1 in equation (1))
  bool sdf_head = true;          // false: the paper's "w/o SDF head" ablation
  float learning_rate = 2e-4f;   // Adam (paper)
  int batch_size = 8;
  int steps = 2000;              // train-vqvae default, overridden by --steps
  int checkpoint_every = 200;    // steps between checkpoints
  int log_every = 10;            // steps between log.jsonl lines

  template <class V>
  void visit(V& v) {
    v("codebook_size", codebook_size);
    v("code_dim", code_dim);
    v("base_channels", base_channels);
    v("commitment", commitment);
    v("ema_decay", ema_decay);
    v("dead_code_threshold", dead_code_threshold);
    v("sdf_weight", sdf_weight);
    v("sdf_head", sdf_head);
    v("learning_rate", learning_rate);
    v("batch_size", batch_size);
    v("steps", steps);
    v("checkpoint_every", checkpoint_every);
    v("log_every", log_every);
  }
  void validate(const std::string& where) const;
};

// The LDM's reverse process: DDIM (deterministic, `sample_steps` steps) or DDPM (all T).
enum class Sampler { kDdim, kDdpm };
// "ddim" | "ddpm". Throws ConfigError naming `where` and the value otherwise.
Sampler parseSampler(const std::string& name, const std::string& where);
const char* samplerName(Sampler sampler);  // "ddim" | "ddpm"

// The anchor-conditioned latent diffusion model (Method, "Anchor Conditions",
// "Denoising process", "Training Policy"). Small CPU defaults; configs/paper_*.json
// hold the paper's optimiser settings.
struct LdmConfig {
  int base_channels = 32;        // U-Net width at the latent resolution; x2 at each coarser level
  int levels = 3;                // resolutions (K/4, K/8, K/16 for 3 levels)
  int res_blocks = 1;            // residual blocks per level (encoder side; decoder has one more)
  bool attention = true;         // self-attention at the coarsest level
  int cond_channels = 32;        // output width of the condition down-sampling network
  int timesteps = 1000;          // T of the forward process
  std::string schedule = "cosine";  // cosine | linear (beta 1e-4 .. 0.02)
  float learning_rate = 2e-4f;   // AdamW; the paper uses 1e-5 over 450 GPU epochs
  float weight_decay = 0.01f;
  float ema_decay = 0.999f;      // EMA of the weights used for sampling (0: off)
  float mask_prob = 0.5f;        // stochastic context masking: P(context object is pending)
  bool anchor_shift = true;      // δ and δ_l of the Training Policy (off: the ablation)
  bool pending = true;           // c_p from the pending anchors (off: the ablation)
  Sampler sampler = Sampler::kDdim;
  int sample_steps = 50;         // DDIM steps (DDPM always runs all T)
  int batch_size = 16;
  int steps = 20000;             // train-ldm default, overridden by --steps
  int checkpoint_every = 200;
  int log_every = 10;

  template <class V>
  void visit(V& v) {
    v("base_channels", base_channels);
    v("levels", levels);
    v("res_blocks", res_blocks);
    v("attention", attention);
    v("cond_channels", cond_channels);
    v("timesteps", timesteps);
    v("schedule", schedule);
    v("learning_rate", learning_rate);
    v("weight_decay", weight_decay);
    v("ema_decay", ema_decay);
    v("mask_prob", mask_prob);
    v("anchor_shift", anchor_shift);
    v("pending", pending);
    v("sampler", sampler);
    v("sample_steps", sample_steps);
    v("batch_size", batch_size);
    v("steps", steps);
    v("checkpoint_every", checkpoint_every);
    v("log_every", log_every);
  }
  void validate(const std::string& where) const;
};

struct ProjectConfig {
  std::string name = "room_cpu";
  VoxelConfig voxel;
  BlockConfig block;
  RetrieveConfig retrieve;
  VqvaeConfig vqvae;
  LdmConfig ldm;

  template <class V>
  void visit(V& v) {
    v("name", name);
    v.section("voxel", voxel);
    v.section("block", block);
    v.section("retrieve", retrieve);
    v.section("vqvae", vqvae);
    v.section("ldm", ldm);
  }
  void validate(const std::string& where) const;
};

// Reads a config file over the defaults. Throws ConfigError naming the file and key
// for unknown keys, wrong types and out-of-range values. Its "placement" section is not
// part of the ProjectConfig (it is no property of a model, and no run saves it):
// placementSection reads it for `retrieve` and `generate` (retrieve/retriever.h).
ProjectConfig loadConfig(const std::filesystem::path& path);
inline constexpr const char* kPlacementSection = "placement";
// The config file's "placement" object ({} without one or for an empty path); its keys
// are checked where they are applied (applyPlacementConfig). ConfigError naming the file.
Json placementSection(const std::filesystem::path& path);
// Same, from JSON already parsed; `origin` names it in errors.
ProjectConfig configFromJson(const Json& j, const std::string& origin);
// The resolved config as JSON (every field, defaults included).
Json configToJson(const ProjectConfig& cfg);
// Writes the resolved config into `dir`/config.json atomically.
void saveResolvedConfig(const ProjectConfig& cfg, const std::filesystem::path& dir);

}  // namespace voxscene
