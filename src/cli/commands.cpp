#include "cli/command.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "voxscene/error.h"

namespace voxscene::cli {

namespace {

CLI::Validator numberCheck(double lo, double hi, bool open_lo) {
  std::ostringstream text;
  text << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
  const std::string desc = text.str();
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        const bool ok = end != value.c_str() && *end == '\0' && std::isfinite(v) && (open_lo ? v > lo : v >= lo) &&
                        v <= hi;
        return ok ? std::string() : "'" + value + "' is not a finite number in " + desc;
      },
      "NUMBER in " + desc);
}

}  // namespace

unsigned long long parseSeed(const std::string& value) {
  const bool digits = !value.empty() && value.size() <= 20 && value.find_first_not_of("0123456789") == std::string::npos;
  errno = 0;
  const unsigned long long v = digits ? std::strtoull(value.c_str(), nullptr, 10) : 0;
  if (!digits || errno == ERANGE)
    throw CLI::ValidationError("--seed", "'" + value.substr(0, 40) + "' is not an integer from 0 to 18446744073709551615");
  return v;
}

CLI::Validator finiteIn(double lo, double hi) { return numberCheck(lo, hi, false); }
CLI::Validator positive(double hi) { return numberCheck(0, hi, true); }

void addSamplerOption(CLI::App& sub, std::optional<Sampler>& out, const std::string& help) {
  sub.add_option_function<std::string>(
      "--sampler", [&out](const std::string& name) { out = parseSampler(name, "--sampler"); }, help);
}

void addPlacementOptions(CLI::App& sub, RetrieveOptions& opt, const std::string& when, PlacementFlags& flags) {
  // "Stretch ..." for retrieve, "With --retrieve: stretch ..." for generate.
  auto help = [&when](std::string text) {
    if (!when.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
    return when + text;
  };
  auto off = [&](const char* flag, bool& field, const char* key, const std::string& text) {
    flags.add(sub.add_flag(flag, [&field](std::int64_t) { field = false; }, help(text)), key);
  };
  auto number = [&](const char* flag, float& field, const char* key, const std::string& text, double hi) {
    flags.add(sub.add_option(flag, field, help(text))->check(finiteIn(0, hi)), key);
  };
  off("--no-fit", opt.fit_to_voxels, "fit_to_voxels",
      "Stretch each model to its voxels' bounding box (the paper) instead of fitting it to the voxels");
  off("--no-anchor-first", opt.anchor_first, "anchor_first",
      "Fit every model to its voxels, even where its anchor's box is free");
  flags.add(sub.add_option_function<std::string>(
                   "--anchor-starts",
                   [&opt](const std::string& v) { opt.anchor_starts = anchorStartModeFromString(v); },
                   help("Where each model starts from: auto (its anchor, unless the scene's anchors crowd each "
                        "other: then their separation by the box solver, moved half way to the voxels), anchors "
                        "(always the anchor), solved (always the separation)"))
                ->check(CLI::IsMember({"auto", "anchors", "solved"})),
            "anchor_starts");
  off("--no-settle", opt.settle, "settle", "No final settle of the placed models (the paper's pipeline)");
  number("--settle-move", opt.settle_max_move, "settle_max_move",
         "Settle: the largest translation of an object, metres (default: one layout voxel)", 1);
  number("--settle-shrink", opt.settle_max_shrink, "settle_max_shrink",
         "Settle: the largest shrink per axis, a share of the extent (default 0.05)", 0.5);
  number("--settle-turn", opt.settle_max_turn_deg, "settle_max_turn_deg",
         "Settle: the largest turn that squares an object with a wall, degrees (default 10; 0: none)", 45);
  flags.add(sub.add_flag("--settle-contact-ok", opt.settle_contact_ok,
                         help("Settle: surface layers that touch are not a collision (only cores meeting are)")),
            "settle_contact_ok");
  off("--no-last-resort", opt.last_resort, "last_resort",
      "After the settle, leave a model at its planner's size that still collides as it is, instead of shrinking it "
      "in x/z as far as that is worth it and then moving it to the nearest place of fewer collisions within E "
      "layout voxels (ablation)");
  off("--no-separate", opt.separate, "separate",
      "After the last resort, leave a model that still collides as it is, instead of moving it to the nearest free "
      "place within twice the way out of its collision (at most four times its depth) (ablation)");
}

void applyConfigPlacement(const CommonOptions& common, const PlacementFlags& flags, RetrieveOptions& opt) {
  std::set<std::string> given;
  for (const auto& [flag, key] : flags.keys)
    if (flag->count() > 0) given.insert(key);
  applyPlacementConfig(placementSection(common.config), common.config + ": " + kPlacementSection, given, opt);
}

const std::vector<Command>& commandTable() {
  static const char* const kData = "1. Data: CAD models, scenes, voxels, blocks";
  static const char* const kTraining = "2. Training";
  static const char* const kGeneration = "3. Generation: anchors to finished scenes";
  static const char* const kEvaluation = "4. Evaluation and pictures";
  static const char* const kTools = "5. Tools";
  static const std::vector<Command> table = {
      {kData, "assets", "CAD database tools: import-sh3d (Sweet Home 3D catalogs), index (for retrieval)", setupAssets},
      {kData, "synth", "Synthetic 3D-FRONT scenes and anchors furnished from a CAD folder", setupSynth},
      {kData, "voxelize", "Voxelize 3D-FRONT rooms into OpenVDB instance grids", setupVoxelize},
      {kData, "voxelize-mesh", "Voxelize one mesh into an OpenVDB occupancy grid", setupVoxelizeMesh},
      {kData, "blocks", "Extract the canonical local blocks of voxelized rooms into a sharded cache", setupBlocks},
      {kTraining, "train-vqvae",
       "Train the VQ-VAE of the local blocks (checkpoints, --resume, Ctrl-C or SIGTERM saves)", setupTrainVqvae},
      {kTraining, "eval-vqvae", "Evaluate a VQ-VAE run on the validation blocks (target IoU, context accuracy)",
       setupEvalVqvae},
      {kTraining, "train-ldm", "Train the anchor-conditioned LDM over blocks and a VQ-VAE (checkpoints, --resume)",
       setupTrainLdm},
      {kTraining, "eval-ldm", "Evaluate an LDM run at exact or noisy anchors (GT IoU, empty rate, context overlap)",
       setupEvalLdm},
      {kTraining, "export-model", "Pack a trained LDM and its VQ-VAE into a compact model package (data/models/)",
       setupExportModel},
      {kGeneration, "generate",
       "Anchors (any planner's file) to finished scenes: sampling, CAD retrieval, scene.glb, renders", setupGenerate},
      {kGeneration, "retrieve", "Retrieve CAD models for the objects of result folders (Soft Chamfer) again",
       setupRetrieve},
      {kGeneration, "solve-boxes",
       "Push anchor boxes apart and back inside the floor (the non-learned rival; native anchors out)",
       setupSolveBoxes},
      {kGeneration, "demo", "Generate, retrieve and render the shipped example anchors with the shipped models",
       setupDemo},
      {kEvaluation, "evaluate",
       "The paper's metrics over result folders (I_p, OR, R_o, R_vo, CD, R_s, R_f, GT, KL, FID, KID)", setupEvaluate},
      {kEvaluation, "simulate",
       "Settle result folders under gravity in MuJoCo: stable share, displacements, scene.xml (MJCF) for simulators",
       setupSimulate},
      {kEvaluation, "gt-result", "Turn voxelized ground-truth rooms into result folders (to measure retrieval)",
       setupGtResult},
      {kEvaluation, "render", "Render a scene, result folder or voxel grid to PNG (top, front, persp)", setupRender},
      {kEvaluation, "report",
       "A static HTML page over result folders: metrics table, renders, a 3D viewer of each scene.glb", setupReport},
      {kTools, "doctor", "Print the version, the runtime settings in force (threads, BLAS, malloc) and the data folders",
       setupDoctor},
  };
  return table;
}

}  // namespace voxscene::cli
