#include "voxscene/retrieve/result_retrieval.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/scene_export.h"
#include "voxscene/retrieve/anchor_trust.h"
#include "voxscene/retrieve/settle.h"
#include "voxscene/retrieve/voxel_fit.h"
#include "voxscene/voxel/vdb_io.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The anchor the object was generated from: `anchor_inside` where generation moved the
// file's anchor inside the floor, else `anchor` (docs/formats.md §5).
Box generatedAnchor(const Json& o, const std::string& where) {
  if (o.contains("anchor_inside") && !o["anchor_inside"].is_null())
    return boxFromJson(o["anchor_inside"], where + ".anchor_inside");
  return boxFromJson(requireKey(o, "anchor", where), where + ".anchor");
}

// What the placed models must stay inside: the floor, or a shelf's body (its first
// structure box's footprint; the result's floor is wider than the shelf).
Polygon2 placementBounds(const ResultScene& scene, bool shelf) {
  if (!shelf || scene.structure.empty()) return scene.floor;
  const Box& body = scene.structure.front().box;
  Polygon2 footprint;
  for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
    const glm::vec3 p = body.toWorld(glm::vec3(c.x * body.size.x, 0.f, c.y * body.size.z));
    footprint.emplace_back(p.x, p.z);
  }
  return footprint;
}

Json matrixJson(const glm::mat4& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});  // glm: m[col][row]
  return rows;
}

}  // namespace

ResultRetrievalStats& ResultRetrievalStats::operator+=(const ResultRetrievalStats& o) {
  objects += o.objects;
  placed += o.placed;
  retrieved += o.retrieved;
  fallbacks += o.fallbacks;
  no_model += o.no_model;
  clustered += o.clustered;
  gt_known += o.gt_known;
  gt_top1 += o.gt_top1;
  ms_query += o.ms_query;
  ms_retrieve += o.ms_retrieve;
  ms_fit += o.ms_fit;
  ms_settle += o.ms_settle;
  return *this;
}

ResultRetrievalStats retrieveResultFolder(const fs::path& dir, const AssetIndex& index, const ProjectConfig& cfg,
                                          const RetrieveOptions& opt) {
  const fs::path objects_path = dir / "objects.json";
  const fs::path layout_path = dir / "layout.vdb";
  if (!fs::exists(objects_path)) throw IoError(objects_path.string() + ": no such file (not a result folder?)");
  Json j = readJsonFile(objects_path);
  const std::string w = objects_path.string();
  // Validation (docs/formats.md §5); the JSON itself is edited below, the scene's floor
  // and structure serve the passes at the CAD solids.
  const ResultScene scene = resultSceneFromJson(j, w);
  if (requireString(j, "format", w) != "voxscene-result")
    throw FormatError(w + ": format is '" + j["format"].get<std::string>() + "', expected voxscene-result");
  const std::string room_type = requireString(j, "room_type", w);
  Json& objs = const_cast<Json&>(requireKey(j, "objects", w));
  if (!objs.is_array()) throw FormatError(w + ".objects: expected an array");

  ResultRetrievalStats st;
  st.objects = static_cast<int>(objs.size());
  // The objects to place and their query shapes.
  std::vector<std::size_t> which;
  std::vector<RetrievalObject> queries;
  std::vector<Box> anchors;  // each placed object's generated anchor
  InstanceGrid grid;
  bool grid_read = false;
  const auto t_query = Clock::now();
  double ms_io = 0;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const Json& o = objs[i];
    const std::string wo = w + ".objects[" + std::to_string(i) + "]";
    if (requireString(o, "status", wo) != "placed") continue;
    RetrievalObject q;
    q.category = requireString(o, "category", wo);
    const Box anchor = generatedAnchor(o, wo);
    anchors.push_back(anchor);
    q.box = (opt.method == RetrievalMethod::kSize || !o.contains("box")) ? anchor : boxFromJson(o["box"], wo + ".box");
    if (opt.method == RetrievalMethod::kChamfer) {
      if (!grid_read) {
        const auto t_io = Clock::now();
        if (!fs::exists(layout_path))
          throw IoError(layout_path.string() + ": no such file (the result folder has no voxels)");
        grid = readInstanceGridVdb(layout_path);
        grid_read = true;
        ms_io += msSince(t_io);
      }
      const Json& idx = requireKey(o, "index", wo);
      if (!idx.is_number_integer()) throw FormatError(wo + ".index: expected an integer");
      q.shape = queryShapeFromGrid(grid, idx.get<int>() + 1, q.box, cfg.retrieve.asset_resolution);
    }
    which.push_back(i);
    queries.push_back(std::move(q));
  }
  st.placed = static_cast<int>(which.size());
  st.ms_query = msSince(t_query) - ms_io;

  const auto t_ret = Clock::now();
  const Retriever retriever(index, room_type, cfg.retrieve);
  std::vector<Placement> placed = retriever.retrieve(queries, opt);
  st.ms_retrieve = msSince(t_ret);

  // Each chosen model's raw mesh, read once for the fit and the settle.
  std::map<int, std::shared_ptr<const Mesh>> meshes;
  auto rawMesh = [&](int a) -> const Mesh& {
    auto& m = meshes[a];
    if (!m) m = std::make_shared<const Mesh>(readObj(index.assets()[a].obj_path));
    return *m;
  };

  // The room's fixed geometry, for the passes at the CAD solids below.
  std::vector<Mesh> structure;
  bool structure_read = false;
  auto structureMeshes = [&]() -> const std::vector<Mesh>& {
    if (!structure_read)
      for (const auto& s : scene.structure) {
        if (s.mesh.empty()) continue;
        const fs::path mp = fs::path(s.mesh).is_absolute() ? fs::path(s.mesh) : dir / s.mesh;
        Mesh m = readObj(mp);
        m.transform(boxFitMatrix(m.bounds(), s.box));
        structure.push_back(std::move(m));
      }
    structure_read = true;
    return structure;
  };
  const bool shelf = room_type == "shelf";
  SettleOptions sopt;
  // The evaluation's pitch; on shelves at most one layout voxel, the settle's bound, so
  // that one lattice step is within it.
  const float layout_voxel = requireKey(j, "voxel_size", w).get<float>();
  sopt.pitch = opt.settle_pitch > 0 ? opt.settle_pitch : (shelf ? std::min(0.012f, layout_voxel) : 0.02f);
  sopt.max_move = opt.settle_max_move > 0 ? opt.settle_max_move : layout_voxel;
  sopt.max_shrink = opt.settle_max_shrink;
  sopt.contact_ok = opt.settle_contact_ok;
  sopt.structure_contact_ok = shelf;  // items stand on boards
  const Polygon2 bounds = placementBounds(scene, shelf);
  sopt.max_turn_deg = opt.settle_max_turn_deg;
  // The chosen models as settle objects (those with a model), each placed in `boxes[n]`.
  auto settleObjectsOf = [&](const std::vector<Box>& boxes, std::vector<std::size_t>& of) {
    std::vector<SettleObject> so;
    of.clear();
    for (std::size_t n = 0; n < placed.size(); ++n) {
      if (placed[n].asset < 0) continue;
      SettleObject o;
      o.mesh = rawMesh(placed[n].asset);
      o.mesh.transform(placementMatrix(index.assets()[placed[n].asset], boxes[n]));
      o.box = boxes[n];
      so.push_back(std::move(o));
      of.push_back(n);
    }
    return so;
  };

  // The chosen models fitted to their voxels (one fine solid per model).
  std::vector<std::optional<VoxelFit>> fits(placed.size());
  std::vector<float> shrink_left(placed.size(), -1.f);  // the final settle's shrink bound, < 0: its own
  Json trust_json;                                      // objects.json's anchor_trust, where fitted
  VoxelizeOptions vox;                                  // the layout's voxelizer
  vox.surface_band = cfg.voxel.surface_band;
  vox.parity = cfg.voxel.parity;
  vox.hole_fill = cfg.voxel.hole_fill;
  std::map<int, std::unique_ptr<FineSolid>> solids;
  auto fineSolidOf = [&](int a) -> const FineSolid& {
    auto& fs = solids[a];
    if (!fs) fs = std::make_unique<FineSolid>(rawMesh(a), grid.lattice().voxel_size, vox);
    return *fs;
  };
  std::vector<std::int32_t> ids(placed.size(), 0);  // instance ids in the layout grid
  for (std::size_t n = 0; n < placed.size(); ++n) ids[n] = objs[which[n]]["index"].get<int>() + 1;
  // An anchor is shifted at most by what the model was trained to correct (E voxels).
  const glm::ivec3 E = cfg.block.shift_extent;
  const float anchor_reach = static_cast<float>(std::max(1, std::max(E.x, E.z))) * layout_voxel;
  // What a shelf's items stand on (its structure), read where first needed.
  std::vector<const Mesh*> boards;
  auto supports = [&]() -> const std::vector<const Mesh*>& {
    if (shelf && boards.empty())
      for (const Mesh& m : structureMeshes()) boards.push_back(&m);
    return boards;
  };
  if (opt.method == RetrievalMethod::kChamfer && opt.fit_to_voxels && grid_read) {
    const auto t_fit = Clock::now();
    VoxelFitOptions fit_opt;
    fit_opt.anchor_reach = anchor_reach;
    std::vector<Box> anchor_boxes(placed.size());
    std::vector<bool> at_anchor(placed.size(), false);      // placed at (or shifted off) the anchor
    std::vector<glm::vec2> to_anchor(placed.size(), glm::vec2(0.f));  // x/z from the start to the anchor
    // Where each object starts from: its anchor, or in a scene whose anchors, furnished
    // with the chosen models, collide with each other, their separation moved towards
    // the voxels (anchor_trust.h); on a shelf, in x/z inside its body (items on
    // different boards do not meet), and the support below decides the height.
    AnchorStarts starts{0.0, false, 0.f, anchors};
    if (opt.anchor_first && !bounds.empty()) {
      std::vector<glm::vec3> voxel_centres;
      for (const RetrievalObject& q : queries) voxel_centres.push_back(q.box.position);
      std::vector<std::size_t> of;
      const std::vector<SettleObject> at_anchors = settleObjectsOf(anchors, of);
      AnchorTrustOptions trust = opt.anchor_trust;
      if (opt.anchor_starts == AnchorStartMode::kAnchors) trust.untrusted = 1.0;  // no crowding exceeds it
      if (opt.anchor_starts == AnchorStartMode::kSolved) trust.untrusted = -1.0;
      trust.max_solver_move = 2.f * fit_opt.anchor_reach;
      starts = anchorStarts(anchors, voxel_centres, bounds, anchorCrowding(at_anchors, sopt.pitch), trust);
      trust_json = {{"crowding", starts.crowding}, {"solved", starts.solved}, {"voxel_weight", starts.voxel_weight}};
    }
    // A shelf's items stand on its boards: each starts with its bottom on the highest
    // surface of the structure under its centre, at or below that centre (the
    // evaluation's support, shelf_metrics.h); a planner's height error sinks an item
    // into a board or lifts it off, and no move in x/z mends either.
    for (Box& b : starts.boxes) standOnSupport(b, supports());
    for (std::size_t n = 0; n < placed.size(); ++n) {
      const int a = placed[n].asset;
      if (a < 0) continue;
      const IndexedAsset& asset = index.assets()[a];
      const std::int32_t id = ids[n];
      const Box& anchor = starts.boxes[n];
      fits[n] = fitToVoxels(fineSolidOf(a), asset.centre, asset.half_size, grid, id, queries[n].box, vox.surface_band,
                            scene.floor, fit_opt, opt.anchor_first ? &anchor : nullptr);
      standOnSupport(fits[n]->box, supports());  // on what is under it where it went
      anchor_boxes[n] = fits[n]->box;
      if (fits[n]->placement == FitPlacement::kAnchor || fits[n]->placement == FitPlacement::kAnchorShifted) {
        // The anchor's box as the fit made it (on its support), back at the anchor.
        anchor_boxes[n].position.x = anchor.position.x;
        anchor_boxes[n].position.z = anchor.position.z;
        at_anchor[n] = true;
      } else if (fits[n]->placement == FitPlacement::kAnchorSizeAtVoxels) {
        // The anchor's box at the voxels: it comes back towards the anchor as far as free.
        to_anchor[n] = glm::vec2(anchor.position.x - anchor_boxes[n].position.x,
                                 anchor.position.z - anchor_boxes[n].position.z);
        at_anchor[n] = true;
      }
      placed[n].matrix = placementMatrix(asset, anchor_boxes[n]);
    }
    // Anchor first at the CAD solids: the fit tested each anchor against the others'
    // generated voxels (a 7.5 cm lattice, where they may not end up); now that every
    // model is placed, each model kept at its anchor or shifted off it starts from the
    // anchor again and takes the nearest place within anchor_reach where its solid,
    // shrunk by at most the settle's bound, is free of the others' solids, the
    // structure and the walls (anchorShiftOptions); one with the anchor's size at the
    // voxels moves towards its anchor as far as that is free. Models fitted to their
    // voxels stay where the fit put them. The final settle may shrink them by what is
    // left of its bound.
    if (opt.anchor_first && std::any_of(at_anchor.begin(), at_anchor.end(), [](bool b) { return b; })) {
      std::vector<std::size_t> of;
      std::vector<SettleObject> so = settleObjectsOf(anchor_boxes, of);
      for (std::size_t k = 0; k < so.size(); ++k) {
        so[k].max_move = at_anchor[of[k]] ? fit_opt.anchor_reach : 0.f;
        so[k].preferred = to_anchor[of[k]];
      }
      const SettleOptions shift = anchorShiftOptions(sopt, fit_opt.anchor_reach);
      const std::vector<SettleMove> moves = settleObjects(so, bounds, structureMeshes(), shift);
      for (std::size_t k = 0; k < moves.size(); ++k) {
        const std::size_t n = of[k];
        if (!at_anchor[n]) continue;
        fits[n]->box = moves[k].applied(anchor_boxes[n]);  // moved, shrunk in x/z, squared with a wall
        shrink_left[n] = remainingShrink(moves[k].scale, sopt.max_shrink);
        const IndexedAsset& asset = index.assets()[placed[n].asset];
        fits[n]->iou = voxelIou(fineSolidOf(placed[n].asset), asset.centre, asset.half_size, grid,
                                ids[n], queries[n].box, fits[n]->box, vox.surface_band, scene.floor);
        const glm::vec2 off = glm::vec2(moves[k].translation.x, moves[k].translation.z) - to_anchor[n];
        if (fits[n]->placement != FitPlacement::kAnchorSizeAtVoxels || glm::length(off) < 1e-4f)
          fits[n]->placement = glm::length(off) > 1e-4f ? FitPlacement::kAnchorShifted : FitPlacement::kAnchor;
        placed[n].matrix = placementMatrix(asset, fits[n]->box);
      }
    }
    st.ms_fit = msSince(t_fit);
  }

  // The bounded settle of the placed models.
  std::vector<std::optional<SettleMove>> settled(placed.size());
  const bool settle = opt.settle && (opt.method == RetrievalMethod::kChamfer || opt.settle_size);
  if (settle) {
    const auto t_settle = Clock::now();
    // Each model's box before the settle: fitted, or its voxels'.
    auto unsettledBox = [&](std::size_t n) { return fits[n] ? fits[n]->box : queries[n].box; };
    std::vector<Box> boxes(placed.size());
    for (std::size_t n = 0; n < placed.size(); ++n) boxes[n] = unsettledBox(n);
    std::vector<std::size_t> of;
    std::vector<SettleObject> so = settleObjectsOf(boxes, of);
    for (std::size_t k = 0; k < so.size(); ++k) so[k].max_shrink = shrink_left[of[k]];
    const std::vector<SettleMove> moves = settleObjects(so, bounds, structureMeshes(), sopt);
    for (std::size_t k = 0; k < moves.size(); ++k) {
      const std::size_t n = of[k];
      settled[n] = moves[k];
      placed[n].matrix = moves[k].matrix(so[k].box) * placed[n].matrix;
    }
    // Each model's box as settled; `any_stuck`: whether a fitted one still collides.
    auto settledBoxes = [&](bool& any_stuck) {
      std::vector<Box> boxes(placed.size());
      any_stuck = false;
      for (std::size_t n = 0; n < placed.size(); ++n) {
        boxes[n] = settled[n] ? settled[n]->applied(unsettledBox(n)) : unsettledBox(n);
        any_stuck |= fits[n] && settled[n] && settled[n]->cost_after > 0;
      }
      return boxes;
    };
    // A fitted model whose box the last resort changed: its IoU and matrix anew.
    auto refitted = [&](std::size_t n) {
      const IndexedAsset& asset = index.assets()[placed[n].asset];
      fits[n]->iou = voxelIou(fineSolidOf(placed[n].asset), asset.centre, asset.half_size, grid, ids[n],
                              queries[n].box, fits[n]->box, vox.surface_band, scene.floor);
      placed[n].matrix = settled[n]->matrix(fits[n]->box) * placementMatrix(asset, fits[n]->box);
    };
    // The last resort: a model kept at its planner's size (the fit keeps it wherever the
    // anchor's place is taken) that still collides is shrunk in x/z where it stands,
    // down to 1/max_grow of its extent (the range the fit itself may size a model in),
    // as far as the collisions it removes are worth the solid it gives up; both of two
    // colliding models give way (lastResortOptions).
    // It runs again on the models voxelised anew while it frees something (the settle
    // maps a shrunk model's voxels, which it sees thinner than they are), each model's
    // shrink bound what is left of 1/max_grow.
    const float reach = 1.f - 1.f / VoxelFitOptions{}.max_grow;
    for (int pass = 0; pass < 3 && opt.last_resort; ++pass) {
      std::vector<std::size_t> stuck_of;
      bool any_stuck = false;
      const std::vector<Box> stuck = settledBoxes(any_stuck);
      if (pass == 0 && !any_stuck) break;
      std::vector<SettleObject> at = settleObjectsOf(stuck, stuck_of);
      for (std::size_t k = 0; k < at.size(); ++k) {
        const std::size_t n = stuck_of[k];
        at[k].max_move = 0.f;
        // The first pass shrinks what the settle left colliding; later ones whatever
        // still collides once voxelised anew (the settle's own cost decides).
        at[k].max_shrink =
            fits[n] && (pass > 0 || settled[n]->cost_after > 0) ? remainingShrink(fits[n]->shrink, reach) : 0.f;
      }
      const std::vector<SettleMove> last = settleObjects(at, bounds, structureMeshes(), lastResortOptions(sopt, reach));
      bool freed = false;
      for (std::size_t k = 0; k < last.size(); ++k) {
        const std::size_t n = stuck_of[k];
        if (!fits[n] || !settled[n]) continue;
        if (pass > 0) settled[n]->cost_after = last[k].cost_before;  // as voxelised anew
        // Undone where it did not help (what collides there is not what a shrink frees).
        if (last[k].scale == glm::vec3(1.f) || last[k].cost_after >= last[k].cost_before) continue;
        // The shrink is the fit's (its box, about its centre in x/z), the settle's move
        // stays its own.
        fits[n]->box.size.x *= last[k].scale.x;
        fits[n]->box.size.z *= last[k].scale.z;
        fits[n]->shrink *= last[k].scale;
        settled[n]->cost_after = last[k].cost_after;
        refitted(n);
        freed = true;
      }
      if (!freed) break;
    }
    // The last resort's move: a model that still collides after the shrinks takes the
    // place of fewer collisions nearest its anchor within anchor_reach of where it
    // stands, one model at a time, the one whose place is nearest first
    // (lastResortMoveOptions): a chair whose back is under a table's top goes out from
    // under it, where no step a round frees anything until the last.
    if (opt.last_resort) {
      std::vector<std::size_t> of;
      bool any_stuck = false;
      const std::vector<Box> now = settledBoxes(any_stuck);
      if (any_stuck) {
        std::vector<SettleObject> at = settleObjectsOf(now, of);
        for (std::size_t k = 0; k < at.size(); ++k) {
          const std::size_t n = of[k];
          const bool stuck = fits[n] && settled[n] && settled[n]->cost_after > 0;
          at[k].max_move = stuck ? anchor_reach : 0.f;
          at[k].preferred =
              glm::vec2(anchors[n].position.x - now[n].position.x, anchors[n].position.z - now[n].position.z);
        }
        const std::vector<SettleMove> moves =
            settleObjects(at, bounds, structureMeshes(), lastResortMoveOptions(sopt, anchor_reach, at.size()));
        for (std::size_t k = 0; k < moves.size(); ++k) {
          const std::size_t n = of[k];
          if (!fits[n] || !settled[n] || moves[k].translation == glm::vec3(0.f)) continue;
          Box moved = fits[n]->box;
          moved.position += moves[k].translation;
          // An item moved off the edge of its board is not placed there.
          if (shelf) {
            const Box there = settled[n]->applied(moved);
            Box supported = there;
            standOnSupport(supported, supports());
            if (std::abs(supported.position.y - there.position.y) > sopt.pitch) continue;
          }
          fits[n]->box = moved;
          fits[n]->move += moves[k].translation;
          settled[n]->cost_after = moves[k].cost_after;
          refitted(n);
        }
      }
    }
    st.ms_settle = msSince(t_settle);
  }

  for (std::size_t n = 0; n < which.size(); ++n) {
    Json& o = objs[which[n]];
    const Placement& p = placed[n];
    if (p.asset < 0) {
      // A placed object must have a mesh downstream: without one it is rejected.
      ++st.no_model;
      o.erase("asset");
      o.erase("matrix");
      o.erase("fit");
      o.erase("settle");
      o["status"] = "rejected";
      o["reason"] = "retrieve: the index has no model of class '" + o["category"].get<std::string>() +
                    "' or of a related class for room type " + room_type;
      continue;
    }
    const IndexedAsset& a = index.assets()[p.asset];
    if (!fs::exists(a.obj_path))
      throw IoError(a.obj_path.string() + ": the mesh of asset " + a.model_id + " is gone (rebuild the index)");
    ++st.retrieved;
    st.fallbacks += p.fallback;
    st.clustered += (!p.top.empty() && p.top[0].asset != p.asset);
    o["asset"] = {{"model_id", a.model_id}, {"path", a.obj_path.string()}, {"score", p.score}};
    if (!p.model_class.empty()) o["asset"]["category"] = p.model_class;  // a model of a related class
    o["matrix"] = matrixJson(p.matrix);
    if (fits[n]) {
      o["fit"] = {{"iou", fits[n]->iou},
                  {"initial_iou", fits[n]->initial_iou},
                  {"placement", toString(fits[n]->placement)},
                  {"box", boxToJson(fits[n]->box)}};
      if (fits[n]->shrink != glm::vec3(1.f))
        o["fit"]["shrink"] = {fits[n]->shrink.x, fits[n]->shrink.y, fits[n]->shrink.z};
      if (fits[n]->move != glm::vec3(0.f)) o["fit"]["move"] = {fits[n]->move.x, fits[n]->move.y, fits[n]->move.z};
    } else {
      o.erase("fit");
    }
    if (settled[n]) {
      const SettleMove& m = *settled[n];
      o["settle"] = {{"translation", {m.translation.x, m.translation.y, m.translation.z}},
                     {"scale", {m.scale.x, m.scale.y, m.scale.z}},
                     {"yaw", m.yaw},
                     {"conflicts_before", m.cost_before},
                     {"conflicts_after", m.cost_after}};
    } else {
      o.erase("settle");
    }
    if (o.contains("gt_model_id") && o["gt_model_id"].is_string()) {
      ++st.gt_known;
      st.gt_top1 += o["gt_model_id"].get<std::string>() == a.model_id;
    }
  }
  if (!trust_json.is_null())
    j["anchor_trust"] = trust_json;
  else
    j.erase("anchor_trust");
  resultSceneFromJson(j, w);
  writeJsonFileAtomic(objects_path, j);
  if (opt.export_glb) exportSceneGlb(dir);
  return st;
}

int gtResultFromRoomFolder(const fs::path& room_dir, const fs::path& out, const AnchorScene* anchors) {
  const fs::path side = room_dir / "objects.json";
  const fs::path grid = room_dir / "grid.vdb";
  if (!fs::exists(side)) throw IoError(side.string() + ": no such file (not a `voxscene voxelize` room folder?)");
  if (!fs::exists(grid)) throw IoError(grid.string() + ": no such file (not a `voxscene voxelize` room folder?)");
  const Json s = readJsonFile(side);
  const std::string w = side.string();
  if (requireString(s, "format", w) != "voxscene-room-grid")
    throw FormatError(w + ": format is not voxscene-room-grid");
  Json objects = Json::array();
  const Json& in = requireKey(s, "objects", w);
  if (anchors && anchors->objects.size() != in.size())
    throw FormatError(w + ": " + std::to_string(in.size()) + " objects, but the anchors of scene " + anchors->scene_id +
                      " have " + std::to_string(anchors->objects.size()));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Json& o = in[i];
    const std::string wo = w + ".objects[" + std::to_string(i) + "]";
    const Json& box = requireKey(o, "box", wo);
    boxFromJson(box, wo + ".box");  // validates
    const std::size_t voxels = requireKey(o, "voxels", wo).get<std::size_t>();
    const std::string category = requireString(o, "category", wo);
    Json anchor = box;
    if (anchors) {
      const Box& a = anchors->objects[i];
      if (a.category != category)
        throw FormatError(wo + ": category " + category + ", but anchor objects[" + std::to_string(i) + "] of scene " +
                          anchors->scene_id + " is " + a.category);
      anchor = boxToJson(a);
    }
    Json r = {{"index", requireKey(o, "index", wo)},
              {"category", category},
              {"anchor", anchor},
              {"status", voxels > 0 ? "placed" : "empty"},
              {"voxels", voxels},
              {"box", box},
              {"gt_model_id", requireString(o, "model_id", wo)}};
    if (voxels == 0) r["reason"] = "no voxel in the ground-truth grid";
    objects.push_back(r);
  }
  // The anchors' fixed geometry (a shelf's body): the room folder has none to give.
  Json structure = Json::array();
  if (anchors)
    for (const auto& st : anchors->structure) {
      Json js = boxToJson(st.box);
      js["category"] = st.category;
      js["mesh"] = st.mesh;
      structure.push_back(std::move(js));
    }
  const Json result = {{"format", "voxscene-result"},
                       {"version", 1},
                       {"scene_id", requireString(s, "scene_id", w)},
                       {"room_type", requireString(s, "room_type", w)},
                       {"voxel_size", requireKey(s, "voxel_size", w)},
                       {"floor", requireKey(s, "floor", w)},
                       {"height", requireKey(s, "height", w)},
                       {"structure", structure},
                       {"objects", objects}};
  writeFolderAtomically(out, [&](const fs::path& tmp) {
    fs::copy_file(grid, tmp / "layout.vdb");
    writeJsonFileAtomic(tmp / "objects.json", result);
  });
  return static_cast<int>(objects.size());
}

Json toJson(const ResultRetrievalStats& s) {
  Json j = {{"objects", s.objects},
            {"placed", s.placed},
            {"retrieved", s.retrieved},
            {"fallbacks", s.fallbacks},
            {"no_model", s.no_model},
            {"clustered", s.clustered},
            {"ms_per_object", s.placed ? (s.ms_query + s.ms_retrieve + s.ms_fit + s.ms_settle) / s.placed : 0.0},
            {"ms_query_per_object", s.placed ? s.ms_query / s.placed : 0.0},
            {"ms_rank_per_object", s.placed ? s.ms_retrieve / s.placed : 0.0},
            {"ms_fit_per_object", s.placed ? s.ms_fit / s.placed : 0.0},
            {"ms_settle_per_object", s.placed ? s.ms_settle / s.placed : 0.0}};
  if (s.gt_known) {
    j["gt_known"] = s.gt_known;
    j["gt_top1"] = s.gt_top1;
    j["gt_top1_rate"] = static_cast<double>(s.gt_top1) / s.gt_known;
  }
  return j;
}

}  // namespace voxscene
