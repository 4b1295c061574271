// Metrics against ground truth: each generated object of a result folder is compared
// with the true object of the same anchor in a ground-truth result folder (docs/formats.md
// §5; `voxscene gt-result` makes them), matched by scene_id and then by `index`, the
// position in the anchor list, which both folders share. A pair whose categories differ
// is not compared (counted as a mismatch). The paper reports none of these; they are
// ours, defined here:
//
//   gt_iou          |V_g ∩ V_t| / |V_g ∪ V_t|, V the solid voxel sets at s_e of the generated
//                   (placed CAD mesh) and the true object (geometry_metrics.h's
//                   solidVoxelSets, one lattice), over pairs where the generated object
//                   is placed with an asset mesh.
//   gt_top1         share of pairs with a retrieved model and a known true model whose
//                   retrieved model_id equals the true one.
//   gt_chamfer      metres: the Chamfer distance of the placed CAD mesh's surface to the
//                   true object's (surface_chamfer.h, 4096 points each), over placed
//                   pairs whose true geometry is a mesh (rules 1–2 below, not its box).
//   gt_centre_error ‖c_g − c_t‖₂, metres, of the box centres (generated: the box its
//                   CAD model was fitted into, from asset + matrix, else `box`; true:
//                   the ground-truth `box`), over placed pairs with both boxes.
//   gt_size_error   (1/3) Σ_axes |2h_g − 2h_t|, metres: the mean per-axis absolute error
//                   of the full box extents (L1 over the axes / 3), in each box's own
//                   canonical axes, same pairs as the centre error.
//   gt_box_ratio    per class, the placed box over the true box per canonical axis
//                   (full extents, x y z) and in volume: the median and the 25th and
//                   75th percentiles over the class's pairs (an unbiased
//                   placement has medians near 1); gt_volume_ratio_median and
//                   gt_centre_error_median pool every class.
// Unplaced generated objects (empty, rejected) enter none of the means; they are counted.
//
// The true object's geometry, first that applies:
//   1. the folder's own asset + matrix, when that asset is the true model (no
//      `gt_model_id`, or equal to it): that mesh through the matrix;
//   2. `gt_model_id` (what gt-result writes) names a model of a given 3D-FUTURE folder:
//      its raw_model.obj fitted to the true `box` (boxFitMatrix; the box of a 3D-FRONT
//      object is its raw bounds placed, so this is the true placement up to mirroring);
//   3. the true `box` as a solid box (flagged `gt_from_box`);
//   4. none (no box either): the pair gets no IoU.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/io/future_db.h"
#include "voxscene/voxel/dense_grid.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

// One object as the comparison sees it. Room frame, metres.
struct ComparedObject {
  int index = 0;                        // docs/formats.md §5 `index`: position in the anchor list
  std::string category;
  bool placed = true;                   // status "placed"
  std::optional<std::string> model_id;  // generated: the retrieved asset; true: the true model
  std::optional<Box> box;               // generated: the fitted box (evaluate.cpp); true: the GT box
  std::shared_ptr<const Mesh> mesh;     // placed in the room frame; nullptr: none
};

// scene_id -> objects.json of every result folder in `gt_root` (findResultFolders: the
// folder itself or up to 3 levels down). Throws IoError when there is none, FormatError naming both files
// when two share a scene_id; a folder whose objects.json cannot be read is logged and
// left out.
std::map<std::string, std::filesystem::path> indexGtFolders(const std::filesystem::path& gt_root);

// The true objects of a ground-truth objects.json (all statuses), with their geometry as
// described above. `future` may be null. Throws IoError / FormatError naming the file
// (and the object) for an unreadable or malformed file or a mesh that cannot be read; a
// true model missing from `future` is a warning (rule 3 then).
std::vector<ComparedObject> readGtObjects(const std::filesystem::path& objects_json, const FutureDatabase* future);

struct GtObjectMetrics {
  int index = 0;
  std::string category;
  std::optional<double> iou, centre_error, size_error, chamfer;
  std::optional<glm::dvec3> size_ratio;  // placed / true full extent per canonical axis
  std::optional<bool> top1;
  bool gt_from_box = false;  // the true geometry is its box (rule 3)
};

struct GtMetrics {
  std::vector<GtObjectMetrics> objects;  // one per compared pair, in index order
  std::size_t pairs = 0;                 // same index, same category
  std::size_t unplaced = 0;              // pairs whose generated object is not placed
  std::size_t category_mismatch = 0;     // same index, other category
  std::size_t missing_generated = 0;     // true objects without a generated one
  std::size_t extra_generated = 0;       // generated objects without a true one
  // Sums and counts behind the means (so scenes pool exactly).
  double iou_sum = 0, centre_sum = 0, size_sum = 0, chamfer_sum = 0;
  std::size_t iou_n = 0, box_n = 0, top1_hits = 0, top1_n = 0, chamfer_n = 0;
  // Per-pair box figures of every scene added (for medians and per-class ratios).
  struct BoxRecord {
    std::string category;
    double centre_error = 0;
    glm::dvec3 size_ratio{1.0};
  };
  std::vector<BoxRecord> box_records;

  std::optional<double> iou() const;
  std::optional<double> top1() const;
  std::optional<double> chamfer() const;
  std::optional<double> centreError() const;
  std::optional<double> sizeError() const;
  std::optional<double> centreErrorMedian() const;
  std::optional<double> volumeRatioMedian() const;
  // Adds another scene's pairs (counts, sums and box records; not the object list).
  GtMetrics& operator+=(const GtMetrics& o);
  // {"gt_iou", "gt_top1", "gt_chamfer", "gt_centre_error", "gt_size_error", "gt_centre_error_median",
  // "gt_volume_ratio_median", "gt_box_ratio"} (null where nothing was compared) and the
  // counts; with `objects`, the per-pair list as "gt_objects".
  Json toJson(bool with_objects) const;
};

// Compares `generated` with `truth` voxelised on `lattice` (the evaluation's), `threads`
// as solidVoxelSets. Repeated indices on one side are a FormatError naming `origin`.
GtMetrics gtMetrics(const std::vector<ComparedObject>& generated, const std::vector<ComparedObject>& truth,
                    const Lattice& lattice, int threads, const std::string& origin);

// The 12 triangles of an oriented box (room frame), outward facing.
Mesh boxMesh(const Box& box);

}  // namespace voxscene
