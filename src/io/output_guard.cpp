#include "voxscene/io/output_guard.h"

#include <cstring>
#include <fstream>
#include <initializer_list>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/result_folder.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

// `n` bytes of a regular file from `from_end` bytes before its end (0: its start); ""
// when it is not one or cannot be read.
std::string bytesOf(const fs::path& file, std::size_t n, bool from_end = false) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return {};
  std::ifstream f(file, std::ios::binary);
  if (from_end) {
    const auto size = fs::file_size(file, ec);
    if (ec) return {};
    f.seekg(static_cast<std::streamoff>(size > n ? size - n : 0));
  }
  std::string bytes(n, '\0');
  f.read(bytes.data(), static_cast<std::streamsize>(n));
  bytes.resize(static_cast<std::size_t>(f.gcount()));
  return bytes;
}
std::string head(const fs::path& file, std::size_t n) { return bytesOf(file, n); }

// A JSON file of ours naming `format` ("format": "voxscene-..."). Its keys are sorted, so
// the key is near the start, or near the end after a long list that sorts before it (a
// block cache's index.json: "blocks" first, thousands of them): the first MB and the
// last 64 KB are read, never the whole file.
bool hasFormat(const fs::path& file, const std::string& format) {
  const std::string key = "\"" + format + "\"";
  return head(file, 1 << 20).find(key) != std::string::npos ||
         bytesOf(file, 1 << 16, true).find(key) != std::string::npos;
}

// What may lie in any output beside the command's own files: the temporaries of an
// interrupted atomic write (the next run cleans them) and the logs the batch scripts
// keep there (scripts/run_shards_local.sh, slurm/generate_array.sbatch: .shard_*;
// run_train_local.sh: .rank_*).
bool isBookkeeping(const fs::path& p) {
  const std::string n = p.filename().string();
  return isTemporaryName(n) || n.rfind(".shard_", 0) == 0 || n.rfind(".rank_", 0) == 0;
}

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

bool isReportFolder(const fs::path& dir) {
  return head(dir / "index.html", 512).find("<title>voxscene report</title>") != std::string::npos;
}

// Whether `own` takes every entry of `dir` but the bookkeeping; the first one it
// refuses in `*stranger`.
template <class Pred>
bool allEntries(const fs::path& dir, Pred own, fs::path* stranger = nullptr) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (isBookkeeping(e.path())) continue;
    if (!own(e.path())) {
      if (stranger) *stranger = e.path();
      return false;
    }
  }
  return !ec;
}

// Result folders at `dir` or up to `depth` levels below (demo: out/<example>/<scene>),
// with what the project's own commands put beside them.
bool isResultsTree(const fs::path& dir, int depth) {
  if (isResultFolder(dir)) return true;
  if (!isDir(dir) || depth == 0) return false;
  return allEntries(dir, [&](const fs::path& p) {
    return isResultsTree(p, depth - 1) || isReportFolder(p) || isOwnOutput(p, OutputKind::kAssetIndex) ||
           isOwnOutput(p, OutputKind::kMetrics) || isOwnOutput(p, OutputKind::kPng);
  });
}

// A folder holding only entries named in `names` (what an interrupted run of the command
// left before the file that marks it done).
bool onlyNamed(const fs::path& dir, std::initializer_list<const char*> names) {
  return isDir(dir) && allEntries(dir, [&](const fs::path& p) {
           const std::string n = p.filename().string();
           for (const char* k : names)
             if (n == k) return true;
           return false;
         });
}

bool isFileKind(OutputKind kind) {
  switch (kind) {
    case OutputKind::kAssetIndex:
    case OutputKind::kMetrics:
    case OutputKind::kPng:
    case OutputKind::kVdb:
    case OutputKind::kAnchors:
      return true;
    default:
      return false;
  }
}

// `inner` is `outer` or lies inside it (by path components, after resolving links and
// dot-dots of the parts that exist).
bool isWithin(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(inner), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(outer), ec);
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai) {
    if (bi->empty()) continue;  // a trailing separator
    if (ai == a.end() || *ai != *bi) return false;
  }
  return true;
}

}  // namespace

std::string describe(OutputKind kind) {
  switch (kind) {
    case OutputKind::kResults: return "result folders (objects.json, layout.vdb)";
    case OutputKind::kReport: return "a report folder (index.html, scenes/)";
    case OutputKind::kModelPackage: return "a model package (model.json)";
    case OutputKind::kTrainingRun: return "a training run (config.json, checkpoint.pt, log.jsonl)";
    case OutputKind::kBlocks: return "a block cache (index.json, shards)";
    case OutputKind::kSynth: return "synthetic scenes (splits.json, houses/, anchors/)";
    case OutputKind::kRooms: return "voxelized rooms (one folder a room)";
    case OutputKind::kCad: return "a CAD folder (3D-FUTURE layout: model_info.json, one folder a model)";
    case OutputKind::kAssetIndex: return "an asset index";
    case OutputKind::kMetrics: return "a metrics.json of evaluate";
    case OutputKind::kLlmBundle: return "an LLM assessment bundle (index.json, a folder a scene)";
    case OutputKind::kPng: return "a PNG image";
    case OutputKind::kVdb: return "an OpenVDB file";
    case OutputKind::kAnchors: return "an anchors file (voxscene-anchors)";
  }
  return "?";
}

bool isOwnOutput(const fs::path& p, OutputKind kind) {
  switch (kind) {
    case OutputKind::kResults:
      return isResultsTree(p, 2);
    case OutputKind::kReport:
      return isReportFolder(p);
    case OutputKind::kModelPackage:
      return hasFormat(p / "model.json", "voxscene-model");
    case OutputKind::kTrainingRun:
      return (present(p / "config.json") || present(p / "checkpoint.pt")) &&
             onlyNamed(p, {"config.json", "checkpoint.pt", "log.jsonl", "commands.txt"});
    case OutputKind::kBlocks:
      return hasFormat(p / "index.json", "voxscene-blocks") ||
             (isDir(p) && allEntries(p, [](const fs::path& e) { return e.filename().string().rfind("shard-", 0) == 0; }));
    case OutputKind::kSynth:
      return hasFormat(p / "splits.json", "voxscene-splits") || hasFormat(p / "synth.json", "voxscene-synth") ||
             onlyNamed(p, {"houses", "future", "anchors", "holdout.json"});
    case OutputKind::kRooms:
      return isDir(p) && allEntries(p, [](const fs::path& e) {
               return hasFormat(e / "objects.json", "voxscene-room-grid") || present(e / "grid.vdb");
             });
    case OutputKind::kCad:
      // A 3D-FUTURE folder (the import merges its model_info.json), or the model folders
      // an interrupted import left.
      return present(p / "model_info.json") ||
             (isDir(p) && allEntries(p, [](const fs::path& e) { return present(e / "raw_model.obj"); }));
    case OutputKind::kAssetIndex:
      return head(p, 8) == "VOXSIDX1";
    case OutputKind::kMetrics: {
      const std::string h = head(p, 1 << 20);
      return h.find("\"summary\"") != std::string::npos && h.find("\"scenes\"") != std::string::npos;
    }
    case OutputKind::kLlmBundle:
      return hasFormat(p / "index.json", "voxscene-llm-bundle") ||
             (isDir(p) && allEntries(p, [](const fs::path& e) { return present(e / "prompt.txt"); }));
    case OutputKind::kPng:
      return head(p, 8) == "\x89PNG\r\n\x1a\n";
    case OutputKind::kVdb:
      return head(p, 4) == " BDV";
    case OutputKind::kAnchors:
      return hasFormat(p, "voxscene-anchors");
  }
  return false;
}

void guardOutput(const fs::path& out, OutputKind kind, const std::vector<fs::path>& inputs, const std::string& flag) {
  const std::string where = flag + " " + out.string();
  for (const auto& in : inputs) {
    if (in.empty()) continue;
    if (isWithin(in, out))
      throw IoError(where + ": " + (isWithin(out, in) ? "is" : "contains") + " the input " + in.string() +
                    ", which this command would overwrite; choose another output");
  }
  if (isFileKind(kind)) {
    prepareOutputFile(out, flag);
    if (present(out) && !isOwnOutput(out, kind))
      throw IoError(where + ": exists and is not " + describe(kind) + "; refusing to replace it (choose another name)");
    return;
  }
  prepareOutputFolder(out, flag);
  if (!present(out)) return;
  if (!isDir(out)) throw IoError(where + ": is a file, not a folder");
  fs::path stranger;
  // Empty but for bookkeeping, or the command's own.
  if (allEntries(out, [](const fs::path&) { return false; }, &stranger) || isOwnOutput(out, kind)) return;
  throw IoError(where + ": holds files that are not " + describe(kind) +
                (stranger.empty() ? std::string() : " (e.g. '" + stranger.filename().string() + "')") +
                "; refusing to write into it: choose an empty or new folder");
}

}  // namespace voxscene
