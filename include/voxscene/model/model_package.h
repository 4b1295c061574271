// Where a trained model's files are, and the shipped model packages (data/models/).
//
// A model is named in one of two ways wherever a command takes --model:
//   a run folder   RUN/checkpoint.pt (train-ldm's output; its VQ-VAE run is recorded in
//                  the checkpoint), or
//   a package      DIR/model.json + DIR/ldm.pt + DIR/vqvae.pt (export-model's output):
//                  the EMA weights of the LDM and the VQ-VAE's weights, float16, no
//                  optimiser state, with the resolved config, the room types it serves,
//                  the commands that trained it, a summary of its training logs and its
//                  validation numbers. This is what data/models/ ships.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/io/json_io.h"

namespace voxscene {

struct ModelFiles {
  std::filesystem::path ldm;    // LDM checkpoint (full or weights only)
  std::filesystem::path vqvae;  // VQ-VAE checkpoint; empty: the run recorded in `ldm`
};

// `model`: a run folder, a package folder or a checkpoint file; `vqvae` (optional)
// overrides the VQ-VAE (a run folder or a checkpoint file). Throws IoError naming
// `model` when it is none of these.
ModelFiles resolveModelFiles(const std::filesystem::path& model, const std::filesystem::path& vqvae = {});

// A VQ-VAE run folder or checkpoint file -> the checkpoint file.
std::filesystem::path vqvaeCheckpoint(const std::filesystem::path& run_or_file);

// The shipped packages: $VOXSCENE_MODELS, else dataDir()/data/models (util/data_dir.h).
std::filesystem::path modelsDir();

// The package of `dir` (modelsDir() when empty) whose model.json lists `room_type`.
// Throws ConfigError naming the folder and the room types it does serve.
std::filesystem::path defaultModelFor(const std::string& room_type, const std::filesystem::path& dir = {});

// model.json of a package; FormatError names the file and field.
struct ModelPackageInfo {
  std::string name;
  std::vector<std::string> room_types;
  Json json;  // the whole file
};
ModelPackageInfo readModelPackage(const std::filesystem::path& dir);
// Whether `dir` is a package (holds model.json), not a run folder.
bool isModelPackage(const std::filesystem::path& dir);

// Checks a package before its weights are trusted (resolveModelFiles calls it):
// model.json has exactly the known keys with the right types (format voxscene-model,
// version 1, known room types, files that are plain names in the folder); each file
// listed under "sha256" has that SHA-256 (a package without the list is accepted with a
// warning); config.json is a valid config equal to the one stored with the LDM's weights;
// class_names, block_size and voxel_size agree with the LDM checkpoint. Throws
// FormatError naming the file and field.
void verifyModelPackage(const std::filesystem::path& dir);

struct ExportModelOptions {
  std::filesystem::path ldm_run;    // run folder of train-ldm
  std::filesystem::path vqvae_run;  // empty: the VQ-VAE run recorded in the LDM checkpoint
  std::filesystem::path out;        // package folder (replaced atomically)
  std::string name;                 // empty: the folder's name
  std::vector<std::string> room_types;
  // JSON files of eval-ldm / eval-vqvae (their stdout), kept under "validation" by
  // file stem.
  std::vector<std::filesystem::path> validation;
};

// Writes the package (to a temporary folder, then renamed over `out`) and returns its
// model.json. The commands come from each run's commands.txt (written by the trainers).
Json exportModelPackage(const ExportModelOptions& opt);

// Summary of a run's log.jsonl: steps, records, training seconds (summed over resumed
// segments), first/last loss and validation loss where logged.
Json summariseTrainingLog(const std::filesystem::path& log_jsonl);

}  // namespace voxscene
