#include "voxscene/model/model_package.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include <spdlog/spdlog.h>

#include "voxscene/blocks/block_shard.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/safe_name.h"
#include "voxscene/model/ldm.h"
#include "voxscene/model/ldm_sampling.h"
#include "voxscene/model/vqvae.h"
#include "voxscene/util/checksum.h"
#include "voxscene/util/data_dir.h"

namespace voxscene {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPackageJson = "model.json";
constexpr const char* kPackageLdm = "ldm.pt";
constexpr const char* kPackageVqvae = "vqvae.pt";

std::vector<std::string> readLines(const fs::path& file) {
  std::vector<std::string> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

fs::path vqvaeCheckpoint(const fs::path& run_or_file) {
  if (fs::is_regular_file(run_or_file)) return run_or_file;
  if (fs::is_regular_file(run_or_file / kPackageJson)) return run_or_file / kPackageVqvae;
  return run_or_file / "checkpoint.pt";
}

ModelFiles resolveModelFiles(const fs::path& model, const fs::path& vqvae) {
  ModelFiles f;
  if (fs::is_regular_file(model)) {
    f.ldm = model;
  } else if (fs::is_regular_file(model / kPackageJson)) {
    verifyModelPackage(model);
    f.ldm = model / kPackageLdm;
    f.vqvae = model / kPackageVqvae;
  } else if (fs::is_regular_file(model / "checkpoint.pt")) {
    f.ldm = model / "checkpoint.pt";
  } else {
    throw IoError(model.string() + ": neither a model package (model.json) nor a train-ldm run (checkpoint.pt)");
  }
  if (!vqvae.empty()) f.vqvae = vqvaeCheckpoint(vqvae);
  return f;
}

fs::path modelsDir() {
  const char* env = std::getenv("VOXSCENE_MODELS");
  if (env && *env) return fs::path(env);
  return dataDir() / "data" / "models";
}

namespace {
// The name and room types of a package's parsed model.json (`where` names the file).
ModelPackageInfo packageInfoFromJson(Json j, const std::string& where) {
  ModelPackageInfo info;
  info.json = std::move(j);
  info.name = requireKey(info.json, "name", where).get<std::string>();
  const Json& rt = requireKey(info.json, "room_types", where);
  if (!rt.is_array() || rt.empty()) throw FormatError(where + ".room_types: expected a non-empty array of room types");
  for (const auto& r : rt) {
    if (!r.is_string()) throw FormatError(where + ".room_types: expected room type names");
    info.room_types.push_back(r.get<std::string>());
  }
  return info;
}
}  // namespace

ModelPackageInfo readModelPackage(const fs::path& dir) {
  const fs::path file = dir / kPackageJson;
  return packageInfoFromJson(readJsonFile(file), file.string());
}

bool isModelPackage(const fs::path& dir) { return fs::is_regular_file(dir / kPackageJson); }

void verifyModelPackage(const fs::path& dir) {
  const fs::path file = dir / kPackageJson;
  const std::string where = file.string();
  const Json j = readJsonFile(file);
  if (!j.is_object()) throw FormatError(where + ": expected a JSON object");
  static const std::set<std::string> known = {"format", "version", "name",   "room_types", "class_names",
                                              "block_size", "voxel_size", "files", "ldm", "vqvae",
                                              "validation", "precision", "bytes", "sha256"};
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) throw FormatError(where + ": unknown key '" + key + "'");
  if (requireNonEmptyString(j, "format", where) != "voxscene-model")
    throw FormatError(where + ": format: expected \"voxscene-model\"");
  const Json& ver = requireKey(j, "version", where);
  if (!ver.is_number_integer() || ver.get<int>() != 1) throw FormatError(where + ": version: expected 1, got " + ver.dump());
  requireNonEmptyString(j, "name", where);
  const ModelPackageInfo info = packageInfoFromJson(j, where);  // model.json is read once
  for (const auto& r : info.room_types)
    if (!isRoomType(r)) throw FormatError(where + ": room_types: unknown room type '" + r + "'");
  const Json& names = requireKey(j, "class_names", where);
  if (!names.is_array() || names.empty()) throw FormatError(where + ": class_names: expected a non-empty array");
  std::vector<std::string> class_names;
  for (std::size_t i = 0; i < names.size(); ++i)
    class_names.push_back(requireNonEmptyString(names[i], where + ".class_names[" + std::to_string(i) + "]"));
  const Json& bs = requireKey(j, "block_size", where);
  if (!bs.is_number_integer() || bs.get<int>() < 4) throw FormatError(where + ": block_size: expected an integer >= 4");
  const float voxel = requireFiniteFloat(requireKey(j, "voxel_size", where), where + ": voxel_size");
  if (!(voxel > 0.f)) throw FormatError(where + ": voxel_size: must be positive");
  const Json& files = requireKey(j, "files", where);
  if (!files.is_object()) throw FormatError(where + ": files: expected an object");
  const std::map<std::string, std::string> expected = {{"ldm", kPackageLdm}, {"vqvae", kPackageVqvae},
                                                       {"config", "config.json"}};
  for (const auto& [key, name] : expected) {
    const std::string got = requireNonEmptyString(files, key, where + ".files");
    if (got != name) throw FormatError(where + ": files." + key + ": expected \"" + name + "\", got \"" + got + "\"");
    if (!fs::is_regular_file(dir / name)) throw IoError((dir / name).string() + ": missing (listed in " + where + ")");
  }

  // Integrity: every listed file has its recorded digest.
  if (!j.contains("sha256")) {
    spdlog::warn("{}: no sha256 list (a package exported before checksums); its files are not verified", where);
  } else {
    const Json& sums = j["sha256"];
    if (!sums.is_object() || sums.empty()) throw FormatError(where + ": sha256: expected an object of file -> digest");
    for (const auto& [name, digest] : sums.items()) {
      requireSafeName(name, where + ": sha256 key");
      const std::string want = requireNonEmptyString(digest, where + ".sha256." + name);
      if (!fs::is_regular_file(dir / name)) throw IoError((dir / name).string() + ": missing (listed in " + where + ")");
      if (sha256File(dir / name) != want)
        throw FormatError((dir / name).string() + ": SHA-256 differs from " + where +
                          " (the file is corrupt or was edited; export the package again)");
    }
    for (const auto& [key, name] : expected)
      if (!sums.contains(name)) throw FormatError(where + ": sha256: no digest for " + name);
  }

  // Consistency with the weights: the config, vocabulary and lattice they were trained with.
  const fs::path ldm = dir / kPackageLdm;
  const Json extra = parseJson(LdmModel::readCheckpointExtra(ldm), ldm.string());
  const ProjectConfig trained = configFromJson(requireKey(extra, "config", ldm.string()), ldm.string() + ": config");
  const ProjectConfig given = loadConfig(dir / "config.json");
  if (configToJson(given) != configToJson(trained))
    throw FormatError((dir / "config.json").string() + ": differs from the config stored with the weights in " +
                      ldm.string() + " (edited? export the package again)");
  const Json& mk = requireKey(extra, "model", ldm.string());
  std::vector<std::string> trained_names;
  for (const auto& n : mk.at("class_names")) trained_names.push_back(n.get<std::string>());
  if (trained_names != class_names)
    throw FormatError(where + ": class_names differ from those of the weights in " + ldm.string());
  if (mk.at("block_size").get<int>() != bs.get<int>() ||
      std::abs(mk.at("voxel_size").get<float>() - voxel) > 1e-6f * voxel)
    throw FormatError(where + ": block_size / voxel_size differ from those of the weights in " + ldm.string());
}

fs::path defaultModelFor(const std::string& room_type, const fs::path& dir_in) {
  const fs::path dir = dir_in.empty() ? modelsDir() : dir_in;
  std::vector<fs::path> packages;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && fs::is_regular_file(e.path() / kPackageJson)) packages.push_back(e.path());
  std::sort(packages.begin(), packages.end());
  std::vector<std::string> served;
  for (const auto& p : packages) {
    const ModelPackageInfo info = readModelPackage(p);
    if (std::find(info.room_types.begin(), info.room_types.end(), room_type) != info.room_types.end()) return p;
    served.push_back(info.name + " (" + joined(info.room_types) + ")");
  }
  throw ConfigError(dir.string() + ": no shipped model for room type '" + room_type + "'" +
                    (served.empty() ? " (no packages here; train one, see README 'How to train')"
                                    : "; packages: " + joined(served)) +
                    "; name a model (a package or a train-ldm run)");
}

Json summariseTrainingLog(const fs::path& log_jsonl) {
  Json s = {{"records", 0}};
  if (!fs::exists(log_jsonl)) return s;
  double seconds = 0, segment = 0;
  int records = 0, segments = 0;
  Json first, last, first_val, last_val;
  for (const std::string& line : readLines(log_jsonl)) {
    const Json j = parseJson(line, log_jsonl.string());
    if (!j.contains("step")) continue;
    ++records;
    const double e = j.value("elapsed_s", 0.0);
    // elapsed_s restarts with every resumed segment of the run.
    if (records == 1 || e < segment) {
      seconds += segment;
      ++segments;
    }
    segment = e;
    if (first.is_null()) first = j;
    last = j;
    if (j.contains("val_loss")) {
      if (first_val.is_null()) first_val = j;
      last_val = j;
    }
  }
  seconds += segment;
  s = {{"records", records}, {"segments", segments}, {"train_seconds", seconds}};
  if (!last.is_null()) {
    s["steps"] = last.at("step");
    s["first"] = first;
    s["last"] = last;
  }
  if (!last_val.is_null()) {
    s["first_val_loss"] = {{"step", first_val.at("step")}, {"val_loss", first_val.at("val_loss")}};
    s["last_val_loss"] = {{"step", last_val.at("step")}, {"val_loss", last_val.at("val_loss")}};
  }
  return s;
}

Json exportModelPackage(const ExportModelOptions& opt) {
  if (opt.room_types.empty()) throw ConfigError("export-model: room_types is empty (give the room types the package serves)");
  const fs::path ldm_ckpt = opt.ldm_run / "checkpoint.pt";
  const Json ldm_extra = parseJson(LdmModel::readCheckpointExtra(ldm_ckpt), ldm_ckpt.string());
  const fs::path vq_run = opt.vqvae_run.empty() ? fs::path(requireKey(ldm_extra, "vqvae", ldm_ckpt.string() + ": extra")
                                                               .get<std::string>())
                                                : opt.vqvae_run;
  const fs::path vq_ckpt = vqvaeCheckpoint(vq_run);
  const Json vq_extra = parseJson(VqvaeModel::readCheckpointExtra(vq_ckpt), vq_ckpt.string());
  const Json& mk = requireKey(ldm_extra, "model", ldm_ckpt.string() + ": extra");
  const ProjectConfig cfg = configFromJson(requireKey(ldm_extra, "config", ldm_ckpt.string()), ldm_ckpt.string());

  std::vector<std::string> class_names;
  for (const auto& n : mk.at("class_names")) class_names.push_back(n.get<std::string>());
  BlockSetConfig bc;
  bc.size = mk.at("block_size").get<int>();
  bc.voxel_size = mk.at("voxel_size").get<float>();
  bc.sdf_truncation = cfg.block.sdf_truncation;
  const VqvaeModel vq = loadVqvaeRun(vq_run, bc, Device::kCpu);
  if (vq.config().code_dim != mk.at("latent_channels").get<int>())
    throw ConfigError(vq_ckpt.string() + ": not the VQ-VAE of " + ldm_ckpt.string() + " (latent channels differ)");
  LdmModel ldm(cfg.ldm, LdmShape{bc.size, vq.config().code_dim, objectClassCount(class_names)}, Device::kCpu, 0);
  ldm.load(ldm_ckpt);

  Json info;
  writeFolderAtomically(opt.out, [&](const fs::path& staged) {
    Json ldm_extra_out = ldm_extra;
    ldm_extra_out["vqvae"] = kPackageVqvae;  // relative to the package
    ldm.saveWeights(staged / kPackageLdm, ldm_extra_out.dump());
    vq.saveWeights(staged / kPackageVqvae, vq_extra.dump());
    writeJsonFileAtomic(staged / "config.json", configToJson(cfg));

    Json validation = Json::object();
    for (const auto& f : opt.validation) validation[f.stem().string()] = readJsonFile(f);
    info = {{"format", "voxscene-model"},
            {"version", 1},
            {"name", opt.name.empty() ? opt.out.filename().string() : opt.name},
            {"room_types", opt.room_types},
            {"class_names", class_names},
            {"block_size", bc.size},
            {"voxel_size", bc.voxel_size},
            {"files", {{"ldm", kPackageLdm}, {"vqvae", kPackageVqvae}, {"config", "config.json"}}},
            {"ldm",
             {{"parameters", ldm.parameterCount()},
              {"steps", ldm.step()},
              {"data", ldm_extra.value("data", "")},
              {"commands", readLines(opt.ldm_run / "commands.txt")},
              {"training", summariseTrainingLog(opt.ldm_run / "log.jsonl")}}},
            {"vqvae",
             {{"parameters", vq.parameterCount()},
              {"steps", vq.step()},
              {"data", vq_extra.value("data", "")},
              {"commands", readLines(vq_ckpt.parent_path() / "commands.txt")},
              {"training", summariseTrainingLog(vq_ckpt.parent_path() / "log.jsonl")}}},
            {"validation", validation},
            {"precision", "float16 weights (the LDM's EMA weights), float32 at run time"}};
    info["bytes"] = fs::file_size(staged / kPackageLdm) + fs::file_size(staged / kPackageVqvae);
    info["sha256"] = Json::object();
    for (const char* name : {kPackageLdm, kPackageVqvae, "config.json"}) info["sha256"][name] = sha256File(staged / name);
    writeJsonFileAtomic(staged / kPackageJson, info);
  });
  return info;
}

}  // namespace voxscene
