// `voxscene report RESULTS --out DIR`: a static HTML page a person opens (file://, offline)
// over result folders (docs/formats.md §5): a table of the scenes with their metrics
// (the geometric metrics of `evaluate`) and status counts, then per scene the anchors
// and the result from above side by side, the perspective render, and an interactive
// three.js viewer of its scene.glb.
//
// DIR gets: index.html; three/ (three.min.js, GLTFLoader.js, OrbitControls.js of npm's
// `three` 0.147, the last with classic scripts, which load from file:// where ES
// modules do not); scenes/<k>_anchors.png, <k>_result.png, <k>_persp.png and <k>_glb.js
// (the scene.glb as base64, a classic script: file:// pages cannot fetch files).
#pragma once

#include <cstddef>
#include <filesystem>

#include "voxscene/io/json_fwd.h"

namespace voxscene {

struct ReportOptions {
  std::filesystem::path results;  // a result folder, or a folder holding them (up to 3 levels down)
  std::filesystem::path out;      // replaced atomically
  std::filesystem::path three;    // the three.js files; empty: dataDir()/data/web/three
  int image_size = 320;           // pixels of the renders
  int threads = 0;                // renderer threads (<= 0: all)
};

struct ReportResult {
  std::size_t scenes = 0, with_viewer = 0, metrics_failed = 0;
  std::filesystem::path index;  // DIR/index.html
};

// Throws IoError when `results` holds no result folder; ConfigError naming the folder
// when the three.js files are missing (scripts/setup.sh installs them); readers' errors
// naming the file. A scene whose metrics cannot be computed (e.g. no retrieved model) is
// listed with "-" and counted in metrics_failed.
ReportResult writeHtmlReport(const ReportOptions& opt);

Json toJson(const ReportResult& r);

}  // namespace voxscene
