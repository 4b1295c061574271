#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/config.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/util/limits.h"
#include "voxscene/voxel/room_voxelizer.h"
#include "voxscene/voxel/vdb_io.h"
#include "voxscene/voxel/voxelize_job.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene::cli {

ProjectConfig resolveConfig(const CommonOptions& common) {
  return common.config.empty() ? ProjectConfig{} : loadConfig(common.config);
}

Action setupVoxelize(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<VoxelizeJobOptions>();
  sub.add_option("--front", opt->front, "3D-FRONT house JSON, or a folder of them")->required();
  sub.add_option("--future", opt->future, "3D-FUTURE-format model folder")->required();
  sub.add_option("--room-type", opt->room_type, "bedroom|livingroom|diningroom|library|shelf")
      ->check(CLI::IsMember(roomTypes()));
  sub.add_option("--out", opt->out, "Output folder (one sub-folder per room)")->required();
  sub.add_flag("--overwrite", opt->overwrite, "Redo rooms whose output exists (default: skip them)");
  return [opt, &common] {
    guardOutput(opt->out, OutputKind::kRooms, {opt->front, opt->future});
    opt->config = resolveConfig(common);
    opt->threads = common.threads;
    spdlog::info("config: {}", configToJson(opt->config).dump());
    const VoxelizeJobResult r = runVoxelizeJob(*opt);
    std::cout << Json{{"out", opt->out.string()},
                      {"rooms", r.rooms_written},
                      {"objects", r.objects},
                      {"rooms_existing", r.rooms_existing},
                      {"rooms_failed", r.rooms_failed},
                      {"houses_failed", r.houses_failed},
                      {"furniture_skipped", r.objects_skipped}}
                     .dump()
              << "\n";
    if (r.rooms_failed || r.houses_failed) throw Error("some rooms failed (see the log above)");
  };
}

Action setupVoxelizeMesh(CLI::App& sub, const CommonOptions& common) {
  struct Args {
    std::string mesh, out;
    float voxel_size = 0.f;
    int resolution = 0;
    float band = -1.f;
    bool no_parity = false, no_hole_fill = false;
  };
  auto a = std::make_shared<Args>();
  sub.add_option("mesh", a->mesh, "Mesh file (.obj)")->required();
  sub.add_option("--voxel-size", a->voxel_size, "Voxel size in mesh units (default: from --config)")
      ->check(positive(1e6));
  sub.add_option("--resolution", a->resolution, "Voxels on the largest extent (instead of --voxel-size)")
      ->check(CLI::Range(1, 100000));
  sub.add_option("--band", a->band, "Surface band in voxels (default: from --config)")
      ->check(finiteIn(0, 100));
  sub.add_flag("--no-parity", a->no_parity, "Disable Embree ray parity");
  sub.add_flag("--no-hole-fill", a->no_hole_fill, "Disable the exterior flood fill");
  sub.add_option("--out", a->out, "Output .vdb")->required();
  return [a, &common] {
    guardOutput(a->out, OutputKind::kVdb, {a->mesh});
    const ProjectConfig cfg = resolveConfig(common);
    ObjReadReport rep;
    const Mesh mesh = readObj(a->mesh, &rep);
    if (rep.dropped_triangles) spdlog::warn("{}: {} degenerate triangles dropped", a->mesh, rep.dropped_triangles);
    Lattice lat;
    const Aabb b = mesh.bounds();
    lat.voxel_size = cfg.voxel.voxel_size;
    if (a->voxel_size > 0.f) lat.voxel_size = a->voxel_size;
    if (a->resolution > 0) {
      const glm::vec3 e = b.extent();
      lat.voxel_size = std::max(e.x, std::max(e.y, e.z)) / static_cast<float>(a->resolution);
      lat.origin = b.lo;
    }
    if (!(lat.voxel_size > 0.f)) throw ConfigError("voxelize-mesh: the voxel size must be positive");
    VoxelizeOptions vo = voxelizeOptions(cfg.voxel);
    if (a->band >= 0.f) vo.surface_band = a->band;
    if (a->no_parity) vo.parity = false;
    if (a->no_hole_fill) vo.hole_fill = false;
    VoxelizeStats st;
    OccupancyGrid occ;
    try {
      occ = voxelizeMesh(mesh, lat, vo, &st);
    } catch (const LimitError& e) {
      throw LimitError(a->mesh + ": " + e.what() + "; a larger --voxel-size or a smaller --resolution needs less");
    }
    writeOccupancyVdb(a->out, occ, lat);
    Json j = toJson(st);
    j["mesh"] = a->mesh;
    j["out"] = a->out;
    j["voxel_size"] = lat.voxel_size;
    j["dims"] = {occ.dims.x, occ.dims.y, occ.dims.z};
    std::cout << j.dump() << "\n";
  };
}

}  // namespace voxscene::cli
