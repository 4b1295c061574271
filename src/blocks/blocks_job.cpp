#include "voxscene/blocks/blocks_job.h"

#include <algorithm>
#include <chrono>
#include <map>

#include <spdlog/spdlog.h>

#include "voxscene/blocks/block_shard.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/scene_splits.h"
#include "voxscene/util/progress.h"
#include "voxscene/voxel/vdb_io.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

struct PlannedRoom {
  fs::path folder;
  std::string scene_id;
  std::vector<std::string> class_names;
  std::vector<RoomBlockSource::Object> objects;
};

struct ShardPlan {
  std::vector<PlannedRoom> rooms;
  std::size_t blocks = 0;
};

bool emptyObject(const RoomBlockSource::Object& o) { return o.voxels == 0; }

int classOf(const std::vector<std::string>& names, const std::string& category) {
  const auto it = std::find(names.begin(), names.end(), category);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

RoomBlockSource readSidecar(const fs::path& folder, std::vector<std::string>* class_names) {
  const fs::path path = folder / "objects.json";
  const std::string where = path.string();
  if (!fs::exists(path)) throw IoError(where + ": missing (not a room folder of `voxscene voxelize`)");
  const Json j = readJsonFile(path);
  if (!j.is_object()) throw FormatError(where + ": expected an object");
  RoomBlockSource r;
  r.folder = folder;
  const Json& sid = requireKey(j, "scene_id", where);
  if (!sid.is_string()) throw FormatError(where + ".scene_id: expected a string");
  r.scene_id = sid.get<std::string>();
  if (class_names) {
    const Json& cn = requireKey(j, "class_names", where);
    if (!cn.is_array()) throw FormatError(where + ".class_names: expected an array");
    for (const auto& c : cn) {
      if (!c.is_string()) throw FormatError(where + ".class_names: expected strings");
      class_names->push_back(c.get<std::string>());
    }
  }
  const Json& objs = requireKey(j, "objects", where);
  if (!objs.is_array()) throw FormatError(where + ".objects: expected an array");
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const std::string w = where + ".objects[" + std::to_string(i) + "]";
    const Json& o = objs[i];
    RoomBlockSource::Object ob;
    const Json& idx = requireKey(o, "index", w);
    if (!idx.is_number_integer() || idx.get<long long>() < 0)
      throw FormatError(w + ".index: expected a non-negative integer");
    ob.index = idx.get<int>();
    const Json& cat = requireKey(o, "category", w);
    if (!cat.is_string()) throw FormatError(w + ".category: expected a string");
    ob.category = cat.get<std::string>();
    const Json& b = requireKey(o, "box", w);
    ob.box.position = requireVec3(requireKey(b, "position", w + ".box"), w + ".box.position");
    ob.box.size = requireVec3(requireKey(b, "size", w + ".box"), w + ".box.size");
    ob.box.angle = requireFiniteFloat(requireKey(b, "angle", w + ".box"), w + ".box.angle");
    ob.box.category = ob.category;
    if (o.contains("voxels") && o["voxels"].is_number_unsigned()) ob.voxels = o["voxels"].get<std::size_t>();
    else ob.voxels = 1;  // unknown: extract it
    r.objects.push_back(std::move(ob));
  }
  return r;
}

// True when a target voxel lies on the block's outer layer: the object is larger than
// the block (or off-centre) and the block cuts it.
bool targetClipped(const LocalBlock& b) {
  const int k = b.size;
  for (int c = 0; c < k; ++c)
    for (int y = 0; y < k; ++y)
      for (int a = 0; a < k; ++a) {
        const bool edge = a == 0 || y == 0 || c == 0 || a == k - 1 || y == k - 1 || c == k - 1;
        if (edge && b.state[b.offset(a, y, c)] == kBlockTarget) return true;
      }
  return false;
}

std::string shardJsonName(int shard) {
  std::string s = shardFileName(shard);
  return s.substr(0, s.size() - 4) + ".json";
}

}  // namespace

RoomBlockSource readRoomObjects(const fs::path& folder) { return readSidecar(folder, nullptr); }

RoomBlockSource readRoomBlockSource(const fs::path& folder) {
  RoomBlockSource r = readSidecar(folder, nullptr);
  const fs::path vdb = folder / "grid.vdb";
  if (!fs::exists(vdb)) throw IoError(vdb.string() + ": missing (the room folder has objects.json but no grid)");
  r.grid = readInstanceGridVdb(vdb);
  return r;
}

LocalBlock extractObjectBlock(const RoomBlockSource& room, std::size_t i, const LocalBlockOptions& opt) {
  if (i >= room.objects.size())
    throw FormatError((room.folder / "objects.json").string() + ": object " + std::to_string(i) +
                      " out of range (the room has " + std::to_string(room.objects.size()) + " objects)");
  const auto& o = room.objects[i];
  return extractLocalBlock(room.grid, o.box, o.index, opt);
}

namespace {

// Scene id -> split over every --split-file (a scene in two of them is an error).
std::map<std::string, std::string> splitsOf(const std::vector<fs::path>& files) {
  std::map<std::string, std::string> split_of;
  for (const fs::path& file : files)
    for (const auto& [id, name] : readSceneSplits(file)) {
      const auto [it, added] = split_of.emplace(id, name);
      if (!added && it->second != name)
        throw FormatError(file.string() + "." + name + ": scene '" + id + "' is also in split '" + it->second +
                          "' of an earlier --split-file");
    }
  return split_of;
}

// Whether the shard a previous run wrote holds exactly these rooms at this config (its
// JSON is then in `sj`): resume keeps it.
bool keptShard(const fs::path& shard_json, const fs::path& shard_file, const Json& rooms, const Json& bcfg_json,
               Json& sj) {
  if (!fs::exists(shard_json) || !fs::exists(shard_file)) return false;
  bool kept = false;
  try {
    sj = readJsonFile(shard_json);
    kept = sj.value("rooms", Json()) == rooms && sj.value("config", Json()) == bcfg_json &&
           sj.value("bytes", std::uint64_t{0}) == fs::file_size(shard_file);
  } catch (const Error& e) {
    spdlog::warn("{}: unreadable, redoing the shard ({})", shard_json.string(), e.what());
  }
  if (!kept) spdlog::info("{}: rooms or config changed, redoing it", shard_json.string());
  return kept;
}

// Writes shard `shard` (its .vxb and then its JSON, which it returns) from the rooms of
// `sp`: every non-empty object's block with its record.
Json writeShard(int shard, const ShardPlan& sp, const Json& rooms, const Json& bcfg_json, const LocalBlockOptions& lopt,
                const BlocksJobOptions& opt, const std::map<std::string, std::string>& split_of,
                const std::string& split_names, Progress& progress, BlocksJobResult& res) {
  BlockShardWriter writer(opt.out / shardFileName(shard), shard);
  Json blocks = Json::array();
  std::uint64_t vf = 0, vc = 0, vt = 0, clipped = 0;
  for (const auto& pr : sp.rooms) {
    RoomBlockSource src;
    try {
      src = readRoomBlockSource(pr.folder);
    } catch (const Error& e) {
      // A room that cannot be read fails the shard: a kept shard must hold all its rooms.
      throw Error(std::string(e.what()) + " (shard " + std::to_string(shard) + " not written)");
    }
    ++res.rooms_read;
    const auto sit = split_of.find(pr.scene_id);
    if (!opt.split_files.empty() && sit == split_of.end()) spdlog::warn("{}: not in {}", pr.scene_id, split_names);
    for (std::size_t i = 0; i < src.objects.size(); ++i) {
      const auto& o = src.objects[i];
      if (emptyObject(o)) continue;
      const LocalBlock b = extractObjectBlock(src, i, lopt);
      vf += b.count(kBlockFree);
      vc += b.count(kBlockContext);
      vt += b.count(kBlockTarget);
      clipped += targetClipped(b);
      BlockRecord meta;
      meta.scene_id = pr.scene_id;
      meta.object = o.index;
      meta.category = o.category;
      meta.cls = classOf(pr.class_names, o.category);
      meta.box = o.box;
      meta.split = sit == split_of.end() ? "" : sit->second;
      blocks.push_back(blockRecordToJson(writer.add(b, meta)));
      ++res.blocks_written;
      progress.step();
    }
  }
  writer.commit();
  const Json sj = {{"file", shardFileName(shard)}, {"config", bcfg_json}, {"rooms", rooms},
                   {"blocks", blocks},              {"bytes", writer.bytes()},
                   {"voxels", {{"free", vf}, {"context", vc}, {"target", vt}}}, {"clipped", clipped}};
  writeJsonFileAtomic(opt.out / shardJsonName(shard), sj);
  ++res.shards_written;
  res.bytes_written += writer.bytes();
  return sj;
}

}  // namespace

BlocksJobResult runBlocksJob(const BlocksJobOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  opt.config.validate("config");
  if (!fs::is_directory(opt.rooms)) throw IoError(opt.rooms.string() + ": not a folder of room folders");
  if (opt.blocks_per_shard < 1) throw ConfigError("blocks: blocks_per_shard must be at least 1");

  const std::map<std::string, std::string> split_of = splitsOf(opt.split_files);
  std::string split_names;  // for messages and index.json
  for (const fs::path& file : opt.split_files) split_names += (split_names.empty() ? "" : ", ") + file.string();

  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(opt.rooms))
    if (e.is_directory() && fs::exists(e.path() / "objects.json")) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) throw IoError(opt.rooms.string() + ": no room folders (sub-folders with objects.json)");

  BlocksJobResult res;
  res.rooms = folders.size();
  std::vector<ShardPlan> plan(1);
  for (const auto& f : folders) {
    PlannedRoom pr;
    RoomBlockSource r = readSidecar(f, &pr.class_names);
    pr.folder = f;
    pr.scene_id = r.scene_id;
    pr.objects = std::move(r.objects);
    const std::size_t n = static_cast<std::size_t>(
        std::count_if(pr.objects.begin(), pr.objects.end(), [](const auto& o) { return !emptyObject(o); }));
    res.objects_empty += pr.objects.size() - n;
    if (plan.back().blocks >= static_cast<std::size_t>(opt.blocks_per_shard)) plan.emplace_back();
    plan.back().blocks += n;
    plan.back().rooms.push_back(std::move(pr));
  }
  res.shards = plan.size();
  // One vocabulary per cache: the LDM's class channels index it.
  const std::vector<std::string> class_names = plan.front().rooms.front().class_names;
  for (const auto& sp : plan)
    for (const auto& r : sp.rooms)
      if (r.class_names != class_names)
        throw FormatError((r.folder / "objects.json").string() + ".class_names: differs from " +
                          (plan.front().rooms.front().folder / "objects.json").string() +
                          " (one block cache holds one room type)");

  BlockSetConfig bcfg;
  bcfg.size = opt.config.block.size;
  bcfg.voxel_size = opt.config.voxel.voxel_size;
  bcfg.sdf_truncation = opt.config.block.sdf_truncation;
  const Json bcfg_json = blockSetConfigToJson(bcfg);
  LocalBlockOptions lopt;
  lopt.size = bcfg.size;
  lopt.sdf_truncation = bcfg.sdf_truncation;

  fs::create_directories(opt.out);
  std::size_t total_blocks = 0;
  for (const auto& s : plan) total_blocks += s.blocks;
  Progress progress("blocks", total_blocks);
  Json all_shards = Json::array(), all_blocks = Json::array();
  for (std::size_t si = 0; si < plan.size(); ++si) {
    const int shard = static_cast<int>(si);
    const ShardPlan& sp = plan[si];
    Json rooms = Json::array();
    for (const auto& r : sp.rooms) rooms.push_back(r.scene_id);
    Json sj;
    if (keptShard(opt.out / shardJsonName(shard), opt.out / shardFileName(shard), rooms, bcfg_json, sj)) {
      ++res.shards_kept;
      progress.step(sp.blocks);
    } else {
      sj = writeShard(shard, sp, rooms, bcfg_json, lopt, opt, split_of, split_names, progress, res);
    }
    const Json& blocks = sj["blocks"];
    res.blocks += blocks.size();
    res.bytes += sj["bytes"].get<std::uint64_t>();
    res.voxels_free += sj["voxels"]["free"].get<std::uint64_t>();
    res.voxels_context += sj["voxels"]["context"].get<std::uint64_t>();
    res.voxels_target += sj["voxels"]["target"].get<std::uint64_t>();
    res.blocks_clipped += sj.value("clipped", std::uint64_t{0});
    all_shards.push_back({{"file", shardFileName(shard)},
                          {"blocks", blocks.size()},
                          {"bytes", sj["bytes"]},
                          {"rooms", rooms}});
    for (const auto& b : blocks) all_blocks.push_back(b);
  }
  progress.done();
  // Shards beyond the plan (an earlier run over more rooms) are not part of this set.
  for (int shard = static_cast<int>(plan.size());; ++shard) {
    const fs::path f = opt.out / shardFileName(shard), j = opt.out / shardJsonName(shard);
    if (!fs::exists(f) && !fs::exists(j)) break;
    spdlog::info("{}: beyond this run's {} shards, removed", f.string(), plan.size());
    fs::remove(f);
    fs::remove(j);
  }
  writeJsonFileAtomic(opt.out / "index.json", Json{{"format", "voxscene-blocks"},
                                                   {"version", 1},
                                                   {"config", bcfg_json},
                                                   {"rooms", fs::absolute(opt.rooms).lexically_normal().string()},
                                                   {"class_names", class_names},
                                                   {"split_file", split_names},
                                                   {"shards", all_shards},
                                                   {"blocks", all_blocks}});
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

Json toJson(const BlocksJobResult& r) {
  const double vox = static_cast<double>(r.voxels_free + r.voxels_context + r.voxels_target);
  return Json{{"rooms", r.rooms},
              {"rooms_read", r.rooms_read},
              {"blocks", r.blocks},
              {"blocks_written", r.blocks_written},
              {"objects_empty_skipped", r.objects_empty},
              {"blocks_clipped", r.blocks_clipped},
              {"shards", r.shards},
              {"shards_written", r.shards_written},
              {"shards_kept", r.shards_kept},
              {"mb", static_cast<double>(r.bytes) / 1e6},
              {"bytes_per_block", r.blocks ? static_cast<double>(r.bytes) / r.blocks : 0.0},
              {"seconds", r.seconds},
              {"blocks_per_s", r.seconds > 0 ? r.blocks_written / r.seconds : 0.0},
              {"share_free", vox > 0 ? r.voxels_free / vox : 0.0},
              {"share_context", vox > 0 ? r.voxels_context / vox : 0.0},
              {"share_target", vox > 0 ? r.voxels_target / vox : 0.0}};
}

}  // namespace voxscene
