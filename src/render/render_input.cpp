#include "voxscene/render/render_input.h"

#include <algorithm>
#include <map>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/front_reader.h"
#include "voxscene/io/future_db.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/voxel/vdb_io.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

// The "format" key of a JSON file, or "" when it has none (a 3D-FRONT house).
std::string jsonFormat(const fs::path& p) {
  const Json j = readJsonFile(p);
  if (j.is_object() && j.contains("format") && j["format"].is_string()) return j["format"].get<std::string>();
  return "";
}

fs::path gridFileIn(const fs::path& dir) {
  for (const char* n : {"grid.vdb", "layout.vdb"})
    if (fs::exists(dir / n)) return dir / n;
  return {};
}

RenderScene anchorScene(const AnchorScene& a, const fs::path& origin) {
  RenderScene rs = emptyRenderScene(a);
  for (std::size_t i = 0; i < a.structure.size(); ++i) {
    const AnchorStructure& s = a.structure[i];
    try {
      if (!s.mesh.empty()) {
        Mesh m = readObj(s.mesh);
        m.transform(boxFitMatrix(m.bounds(), s.box));
        rs.addMesh(m, s.category);
        continue;
      }
    } catch (const Error& e) {
      spdlog::warn("{}: {} structure[{}]: {} (drawing its box instead)", origin.string(), a.scene_id, i, e.what());
    }
    rs.addBox(s.box, s.category);
  }
  for (const Box& b : a.objects) rs.addBox(b, b.category);
  return rs;
}

RenderScene gridScene(const fs::path& vdb, const GridRenderOptions& opt) {
  std::map<std::string, std::string> extra;
  const InstanceGrid grid = readInstanceGridVdb(vdb, &extra);
  RenderScene rs = renderSceneFromGrid(grid, opt);
  if (extra.count("scene_id")) rs.scene_id = extra["scene_id"];
  if (extra.count("room_type")) rs.room_type = extra["room_type"];
  // The floor polygon and height from the sidecar, where there is one.
  const fs::path side = vdb.parent_path() / "objects.json";
  if (fs::exists(side)) {
    const Json j = readJsonFile(side);
    const std::string where = side.string();
    if (j.is_object() && j.contains("floor") && j["floor"].is_array()) {
      for (std::size_t i = 0; i < j["floor"].size(); ++i) {
        const Json& p = j["floor"][i];
        if (!p.is_array() || p.size() != 2)
          throw FormatError(where + ": floor[" + std::to_string(i) + "]: expected [x, z]");
        rs.floor.emplace_back(requireFiniteFloat(p[0], where + ": floor[" + std::to_string(i) + "][0]"),
                              requireFiniteFloat(p[1], where + ": floor[" + std::to_string(i) + "][1]"));
      }
    }
    if (j.is_object() && j.contains("height")) rs.height = requireFiniteFloat(j["height"], where + ": height");
    if (rs.scene_id.empty() && j.is_object() && j.contains("scene_id") && j["scene_id"].is_string())
      rs.scene_id = j["scene_id"].get<std::string>();
  }
  return rs;
}

}  // namespace

const char* toString(RenderInputKind k) {
  switch (k) {
    case RenderInputKind::kFrontHouse: return "3D-FRONT house";
    case RenderInputKind::kResultFolder: return "result folder";
    case RenderInputKind::kAnchors: return "anchors file";
    case RenderInputKind::kVoxelGrid: return "voxel grid";
  }
  return "?";
}

RenderInputKind detectRenderInput(const fs::path& path) {
  if (!fs::exists(path)) throw IoError(path.string() + ": no such file or folder");
  if (fs::is_directory(path)) {
    const fs::path oj = path / "objects.json";
    if (fs::exists(oj) && jsonFormat(oj) == kResultFormat) return RenderInputKind::kResultFolder;
    if (!gridFileIn(path).empty()) return RenderInputKind::kVoxelGrid;
    throw IoError(path.string() + ": a folder without a result objects.json, grid.vdb or layout.vdb");
  }
  if (path.extension() == ".vdb") return RenderInputKind::kVoxelGrid;
  if (path.extension() == ".json") {
    const std::string format = jsonFormat(path);
    if (format == kResultFormat) return RenderInputKind::kResultFolder;
    if (format == "voxscene-anchors") return RenderInputKind::kAnchors;
    return RenderInputKind::kFrontHouse;
  }
  throw IoError(path.string() + ": not a .json, .vdb or folder");
}

std::vector<fs::path> expandRenderInputs(const fs::path& path) {
  if (!fs::is_directory(path) || fs::exists(path / "objects.json") || !gridFileIn(path).empty()) return {path};
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(path)) {
    const fs::path& p = e.path();
    if (e.is_directory() ? (fs::exists(p / "objects.json") || !gridFileIn(p).empty())
                         : (p.extension() == ".json" || p.extension() == ".vdb"))
      inputs.push_back(p);
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) return {path};
  return inputs;
}

std::vector<RenderScene> loadRenderScenes(const fs::path& path, const RenderInputOptions& opt) {
  const RenderInputKind kind = detectRenderInput(path);
  spdlog::debug("render: {} is a {}", path.string(), toString(kind));
  std::vector<RenderScene> out;
  switch (kind) {
    case RenderInputKind::kResultFolder:
      out.push_back(renderSceneFromResult(path, opt.result));
      break;
    case RenderInputKind::kAnchors: {
      AnchorReadOptions ao;
      ao.check_categories = false;  // an unknown class is drawn grey, not refused
      const std::vector<AnchorScene> scenes = readAnchors(path, ao);
      if (opt.room >= static_cast<int>(scenes.size()))
        throw ConfigError("render: room " + std::to_string(opt.room) + " out of range: " + path.string() + " has " +
                          std::to_string(scenes.size()) + " scenes");
      for (std::size_t i = 0; i < scenes.size(); ++i)
        if (opt.room < 0 || static_cast<int>(i) == opt.room) out.push_back(anchorScene(scenes[i], path));
      break;
    }
    case RenderInputKind::kVoxelGrid:
      out.push_back(gridScene(fs::is_directory(path) ? gridFileIn(path) : path, opt.grid));
      break;
    case RenderInputKind::kFrontHouse: {
      if (opt.future.empty()) throw ConfigError("render: a 3D-FRONT house needs its 3D-FUTURE folder (--future)");
      if (opt.room_type.empty()) throw ConfigError("render: a 3D-FRONT house needs the room type to draw (--room-type)");
      const FutureDatabase db = FutureDatabase::open(opt.future);
      const ClassTable table = ClassTable::load(opt.room_type);
      FrontReadOptions fo;
      fo.room_type = opt.room_type;
      std::vector<RoomScene> rooms = readFrontHouse(path, db, table, fo);
      if (rooms.empty()) throw Error(path.string() + ": no room of type " + opt.room_type);
      if (opt.room >= static_cast<int>(rooms.size()))
        throw ConfigError("render: room " + std::to_string(opt.room) + " out of range: " + path.string() + " has " +
                          std::to_string(rooms.size()) + " " + opt.room_type + " rooms");
      for (std::size_t i = 0; i < rooms.size(); ++i)
        if (opt.room < 0 || static_cast<int>(i) == opt.room) out.push_back(renderSceneFromRoom(rooms[i]));
      break;
    }
  }
  return out;
}

}  // namespace voxscene
