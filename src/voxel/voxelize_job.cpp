#include "voxscene/voxel/voxelize_job.h"

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/front_reader.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/util/progress.h"
#include "voxscene/voxel/room_voxelizer.h"
#include "voxscene/voxel/vdb_io.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

Json boxJson(const Box& b) {
  return {{"position", {b.position.x, b.position.y, b.position.z}},
          {"size", {b.size.x, b.size.y, b.size.z}},
          {"angle", b.angle}};
}

Json sidecarJson(const RoomScene& scene, const RoomGrid& rg) {
  const InstanceGrid& g = rg.grid;
  Json floor = Json::array();
  for (const auto& p : scene.floor) floor.push_back({p.x, p.y});
  Json objects = Json::array();
  for (const auto& o : rg.objects)
    objects.push_back({{"index", o.index},
                       {"instance", o.index + 1},
                       {"category", o.category},
                       {"model_id", o.model_id},
                       {"box", boxJson(o.box)},
                       {"solid_voxels", o.solid_voxels},
                       {"voxels", o.voxels}});
  return {{"format", "voxscene-room-grid"},
          {"version", 1},
          {"scene_id", scene.scene_id},
          {"room_type", scene.room_type},
          {"raw_type", scene.raw_type},
          {"voxel_size", g.lattice().voxel_size},
          {"origin", {g.lattice().origin.x, g.lattice().origin.y, g.lattice().origin.z}},
          {"grid_lo", {g.lo().x, g.lo().y, g.lo().z}},
          {"grid_dims", {g.dims().x, g.dims().y, g.dims().z}},
          {"floor_centroid", {scene.floor_centroid.x, scene.floor_centroid.y, scene.floor_centroid.z}},
          {"floor", floor},
          {"height", scene.height},
          {"class_names", g.class_names},
          {"structure_voxels", rg.structure_voxels},
          {"objects", objects}};
}

// Writes the room folder under a temporary name, then renames it into place.
void writeRoomFolder(const fs::path& dest, const RoomScene& scene, const RoomGrid& rg, const ProjectConfig& cfg) {
  writeFolderAtomically(dest, [&](const fs::path& tmp) {
    writeInstanceGridVdb(tmp / "grid.vdb", rg.grid, {{"scene_id", scene.scene_id}, {"room_type", scene.room_type}});
    writeJsonFileAtomic(tmp / "objects.json", sidecarJson(scene, rg));
    saveResolvedConfig(cfg, tmp);
  });
}

}  // namespace

VoxelizeJobResult runVoxelizeJob(const VoxelizeJobOptions& opt) {
  const FutureDatabase db = FutureDatabase::open(opt.future);
  const ClassTable table = ClassTable::load(opt.room_type);
  const auto houses = listFrontHouses(opt.front);
  FrontReadOptions ropt;
  ropt.room_type = opt.room_type;
  ropt.default_height = opt.config.voxel.default_room_height;

  VoxelizeJobResult res;
  Progress progress("voxelize houses", houses.size());
  for (const auto& house : houses) {
    ++res.houses;
    std::vector<RoomScene> rooms;
    FrontReadReport report;
    try {
      rooms = readFrontHouse(house, db, table, ropt, &report);
    } catch (const Error& e) {
      spdlog::error("{}", e.what());
      ++res.houses_failed;
      progress.step();
      continue;
    }
    res.objects_skipped += report.skipped.size();
    for (const auto& s : report.skipped)
      spdlog::debug("{}: {} skipped ({}): {}", s.scene_id, s.where, toString(s.reason), s.detail);
    for (const auto& room : rooms) {
      if (!isSafeName(room.scene_id)) {
        spdlog::error("{}: room id '{}' cannot name a folder (one path component expected)", house.string(),
                      room.scene_id);
        ++res.rooms_failed;
        continue;
      }
      const fs::path dest = opt.out / room.scene_id;
      if (fs::exists(dest / "objects.json") && !opt.overwrite) {
        ++res.rooms_existing;
        continue;
      }
      try {
        const RoomGrid rg = voxelizeRoom(room, opt.config.voxel, table.classes(), opt.threads);
        writeRoomFolder(dest, room, rg, opt.config);
        res.objects += rg.objects.size();
        ++res.rooms_written;
      } catch (const Error& e) {
        spdlog::error("{}: {}", room.scene_id, e.what());
        ++res.rooms_failed;
      }
    }
    progress.step();
  }
  progress.done();
  return res;
}

}  // namespace voxscene
