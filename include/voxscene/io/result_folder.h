// `objects.json` of a result folder (docs/formats.md §5), the output of `generate` and
// `retrieve`: read with validation, written exactly as the format says. Room frame,
// metres, +Y up; boxes in the ATISS convention (centre, half extents, yaw).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

inline constexpr const char* kResultFormat = "voxscene-result";
inline constexpr int kResultVersion = 1;

enum class ResultStatus {
  kPlaced,    // "placed"
  kEmpty,     // "empty": no voxel survived
  kRejected,  // "rejected": failed the checks of the rejection policy
};
const char* toString(ResultStatus s);
// nullopt for anything but the three names above.
std::optional<ResultStatus> parseResultStatus(const std::string& s);

// The retrieved CAD model of an object.
struct ResultAsset {
  std::string model_id;
  std::string path;              // raw_model.obj: absolute or relative to objects.json's folder
  std::optional<float> score;    // retrieval score, where the retriever gives one
};

struct ResultObject {
  int index = 0;                 // position in the anchor list (unique, >= 0)
  std::string category;          // class name of the room type's vocabulary
  Box anchor;                    // the anchor as the file gave it (category unused)
  // The anchor moved back inside the floor (a shelf item: its structure's box) before
  // generation, which generation and retrieval used in its place; only where it moved.
  std::optional<Box> anchor_inside;
  ResultStatus status = ResultStatus::kPlaced;
  std::string reason;            // required (non-empty) where status != placed
  std::optional<std::size_t> voxels;  // voxels kept in layout.vdb
  std::optional<Box> box;        // oriented box of the generated voxels
  std::optional<ResultAsset> asset;   // present after `retrieve`, with `matrix`
  std::optional<glm::mat4> matrix;    // raw_model.obj vertices -> room frame
};

// Fixed geometry copied from the anchors (docs/formats.md §4 `structure`): the mesh is
// scaled so that its bounding box has half extents `box.size`, rotated by `box.angle`,
// centred at `box.position`. `box.category` is the class (e.g. "largeshelf").
struct ResultStructure {
  Box box;
  std::string mesh;  // path as written (absolute or relative); may be empty
};

struct ResultScene {
  std::string scene_id;      // the folder's name
  std::string room_type;     // bedroom | livingroom | diningroom | library | shelf
  float voxel_size = 0.075f; // metres, > 0
  Polygon2 floor;            // [x, z] room frame, as written; may be empty for shelves
  float height = 2.8f;       // metres, > 0
  std::vector<ResultStructure> structure;
  std::vector<ResultObject> objects;
  // How the folder was made (docs/formats.md §5 "provenance"): an object with one key a
  // stage ("generate", "retrieve") holding the binary's version and the options in force;
  // null: not recorded (folders of before). Kept as read.
  Json provenance;
};

// Parses and validates. Throws FormatError naming `origin` and the JSON path
// ("objects[2].matrix[3]") for: a `format` other than "voxscene-result", a version
// other than 1, missing or mistyped keys, NaN/inf anywhere, an unknown room type,
// voxel_size or height <= 0, a floor with fewer than 3 vertices or not simple (an
// empty floor is allowed only for shelves), negative sizes, repeated or negative
// indices, an unknown status, a missing reason where not placed, a matrix that is not
// 4 rows of 4 with last row [0,0,0,1], an asset without a matrix or a matrix without
// an asset. Unknown keys are ignored (later stages may add their own).
ResultScene resultSceneFromJson(const Json& j, const std::string& origin);
// The JSON of docs/formats.md §5 (optional fields written only where present).
Json resultSceneToJson(const ResultScene& scene);

// One box of these files, {"position": [x, y, z], "size": [hx, hy, hz], "angle": yaw}.
// Throws FormatError naming `where` for a non-object, missing or non-finite fields, or
// negative half extents.
Box boxFromJson(const Json& j, const std::string& where);
Json boxToJson(const Box& b);
// A `matrix` of these files: 4 rows of 4 numbers, row-major.
Json matrixToJson(const glm::mat4& m);

// `<folder>/objects.json`, or the file itself when `path` names a .json file.
// Throws IoError when missing/unreadable, FormatError as above.
ResultScene readResultObjects(const std::filesystem::path& path);
// Validates (same rules as reading; FormatError naming `path`) and writes atomically.
void writeResultObjects(const std::filesystem::path& path, const ResultScene& scene);

// What a result folder on disk holds, for resume: `generate` skips complete folders,
// redoes broken ones (an interrupted or truncated write, a stage not done) and never
// replaces a folder that is not a result folder without --overwrite.
enum class ResultFolderState {
  kAbsent,    // nothing there
  kComplete,  // manifest.json matches the files (result_manifest.h), lists every stage of
              // `stages`, and objects.json parses and names `scene_id`
  kBroken,    // a result folder, but not complete
  kForeign,   // a file, or a folder with none of objects.json, layout.vdb, manifest.json
};
struct ResultFolderCheck {
  ResultFolderState state = ResultFolderState::kAbsent;
  std::string detail;  // why it is broken or foreign
};
ResultFolderCheck inspectResultFolder(const std::filesystem::path& dir, const std::string& scene_id,
                                      const std::vector<std::string>& stages);
// A folder that holds objects.json, layout.vdb or manifest.json: a result folder,
// complete or not (what is not one is kForeign above).
bool isResultFolder(const std::filesystem::path& dir);

// How deep the readers of results look: generate's OUT/<scene>, demo's
// OUT/<example>/<scene>, a table's OUT/<room type>/<run>/<scene>.
inline constexpr int kResultSearchDepth = 3;
// The folders holding objects.json at `root` or up to `depth` levels below it, sorted by
// path (a result folder's own sub-folders are not searched): what evaluate, report and
// retrieve read. Throws IoError naming `root` when there is none.
std::vector<std::filesystem::path> findResultFolders(const std::filesystem::path& root,
                                                     int depth = kResultSearchDepth);

// An asset or structure mesh path resolved against the folder of objects.json.
std::filesystem::path resolveResultPath(const std::filesystem::path& objects_json, const std::string& p);

// The matrix that places a raw mesh with bounds `raw` into `box` (docs/formats.md §4):
// translate(position) * yaw(angle) * scale(size / half extent of raw) * translate(-centre of raw).
// Axes where `raw` is flat keep scale 1.
glm::mat4 boxFitMatrix(const Aabb& raw, const Box& box);

}  // namespace voxscene
