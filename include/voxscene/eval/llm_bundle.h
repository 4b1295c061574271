// The LLM assessment bundle of a shelf scene (paper, Appendix "LLM assessment"): what an
// external evaluator (a multimodal LLM) is given to grade realism, layout and completion
// 0..10. Nothing here calls a model. One folder a scene:
//
//   <out>/<scene_id>/front.png               front-facing orthographic semantic-colour render
//                                            (renderer.h front view, configs/palette.json =
//                                            the paper's M3D-Shelf colours), shelf frame
//   <out>/<scene_id>/shelf.json              block 1: target shelf/cabinet metadata
//   <out>/<scene_id>/contained_objects.json  block 2: contained/on-shelf object metadata
//   <out>/<scene_id>/semantic_colors.json    block 3: object semantic colour mapping
//   <out>/<scene_id>/camera.json             block 4: camera/render metadata
//   <out>/<scene_id>/prompt.txt              the paper's prompt (Table "Prompt and scoring
//                                            protocol for the M3D-Shelf LLM assessment"),
//                                            placeholders filled, then the four blocks
//   <out>/index.json                         {"format": "voxscene-llm-bundle", "version": 1,
//                                             "scenes": [scene_id, ...]}
//
// Frame of everything (the prompt's "local coordinate system"): the shelf frame of
// shelf_metrics.h (metres, right-handed, +Y up, floor at y = 0, origin below the shelf
// box centre, the opening facing +Z, i.e. the camera). Objects: `location` the centre
// and `size` the half extents [x_half, y_half, z_half] of the object's oriented box (the
// asset's raw bounds through its matrix; its `box` where it has no asset), `yaw`
// (radians, about +Y, relative to the shelf), `aabb` {min, max} the local-frame bounds
// of what is drawn. Every placed object is listed (also one outside the shelf: the
// evaluator is to see it).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/io/json_io.h"

namespace voxscene {

struct LlmBundleOptions {
  int image_size = 1024;  // front.png is image_size × image_size pixels
  float margin = 0.05f;   // renderer.h margin (fraction of the view on every side)
  int threads = 0;        // render threads (the pixels do not depend on it)
};

// The four JSON blocks of the prompt, in its order.
struct LlmBlocks {
  Json shelf, objects, colors, camera;
};

// The prompt's placeholders ({llm_view}, {opening_direction}, {opening_face_name}).
struct LlmPromptFields {
  std::string llm_view = "front-facing orthographic";
  std::string opening_direction = "+Z, towards the camera";
  std::string opening_face_name = "z_max face";
};

// The paper's prompt text, verbatim but for the filled placeholders and LaTeX markup,
// followed by the four blocks as titled ```json fences (one line per top-level entry).
std::string llmEvaluationPrompt(const LlmBlocks& blocks, const LlmPromptFields& fields = {});

// Writes the bundle of the shelf result folder `objects_json` (the folder or its
// objects.json) as <out_root>/<scene_id>/, staged beside it and moved into place (an
// existing one is replaced). Returns that folder. Throws ConfigError when the scene is
// not a shelf; FormatError / IoError (naming file and field) from reading the folder,
// its meshes (shelf_metrics.h's shelfGeometryFromResult) or writing.
std::filesystem::path writeLlmBundle(const std::filesystem::path& objects_json, const std::filesystem::path& out_root,
                                     const LlmBundleOptions& opt = {});

// <out_root>/index.json listing `scene_ids` (atomically).
void writeLlmBundleIndex(const std::filesystem::path& out_root, const std::vector<std::string>& scene_ids);

}  // namespace voxscene
