// The one check every command runs on its output before it writes anything: a command
// replaces or adds to only what is absent, an empty folder, or its own kind of output,
// and never writes over what it reads. Refused: IoError (exit 1), nothing changed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace voxscene {

// What a command writes, recognised by content (the formats of docs/formats.md) or, for
// what an interrupted run left, by the names the command writes.
enum class OutputKind {
  kResults,        // generate, gt-result, demo: result folders (one, or a folder of them, a level or two down)
  kReport,         // report: index.html ("voxscene report"), three/, scenes/
  kModelPackage,   // export-model: model.json of format voxscene-model
  kTrainingRun,    // train-vqvae, train-ldm: config.json beside checkpoint.pt / log.jsonl / commands.txt
  kBlocks,         // blocks: index.json of format voxscene-blocks
  kSynth,          // synth: splits.json (voxscene-splits) or synth.json (voxscene-synth)
  kRooms,          // voxelize: room folders, each objects.json of format voxscene-room-grid
  kCad,            // assets import-sh3d: a 3D-FUTURE folder (model_info.json, model folders)
  kAssetIndex,     // assets index: a .vsidx file
  kMetrics,        // evaluate: metrics.json
  kLlmBundle,      // evaluate --llm-bundle: index.json of format voxscene-llm-bundle, a folder a scene
  kPng,            // render: a PNG file
  kVdb,            // voxelize-mesh: an OpenVDB file
  kAnchors,        // solve-boxes: an anchors file of format voxscene-anchors
};

// What `kind` is, for messages ("a report folder (index.html, scenes/)").
std::string describe(OutputKind kind);

// Whether the existing `path` is `kind`'s own output (a later run may replace it).
bool isOwnOutput(const std::filesystem::path& path, OutputKind kind);

// Refuses (IoError "<flag> <out>: ...", naming what is in the way) an output that
//  - exists and is neither empty nor `kind`'s own output (a folder with a user's files,
//    a file of another format, a folder where a file is meant),
//  - is, or contains, one of `inputs` (the results being reported, the run being
//    exported),
//  - cannot be written (prepareOutputFolder / prepareOutputFile).
// Creates nothing. Inputs that do not exist are compared by their path.
void guardOutput(const std::filesystem::path& out, OutputKind kind, const std::vector<std::filesystem::path>& inputs,
                 const std::string& flag = "--out");

}  // namespace voxscene
