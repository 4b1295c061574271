#include <spdlog/spdlog.h>

#include "io/upstream/upstream.h"
#include "voxscene/error.h"

// M3DLayout's batch output, docs/formats.md §4: example.py writes one
// `{prompt file stem}_results.json` a prompt file, {input_file, ..., results: [...]},
// each result {index (the prompt's 1-based line), prompt, seed, status, processed_at,
// elapsed_sec} with `scene` where status is "success" and `error` where "failed".
namespace voxscene::upstream {

namespace fs = std::filesystem;

bool isM3dLayoutResults(const Json& j) { return j.is_object() && j.contains("results"); }

std::vector<Json> m3dLayoutResultScenes(const Json& j, const std::string& origin, const std::string& stem) {
  const Json& results = j["results"];
  if (!results.is_array()) throw FormatError(origin + ": results: expected a list (M3DLayout's example.py output)");
  // Scene ids as M3DLayout names its GIFs: <prompt file stem>_<index, 4 digits>.
  std::string prompts = stem;
  if (j.contains("input_file") && j["input_file"].is_string())
    prompts = fs::path(j["input_file"].get<std::string>()).stem().string();
  else if (prompts.size() > 8 && prompts.compare(prompts.size() - 8, 8, "_results") == 0)
    prompts.resize(prompts.size() - 8);
  std::vector<Json> out;
  int failed = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Json& r = results[i];
    const std::string w = origin + ": results[" + std::to_string(i) + "]";
    if (!r.is_object()) throw FormatError(w + ": expected an object");
    // A line number: 1 to a billion (2^64 - 1 reads as unsigned, -5 as negative).
    constexpr long long kMaxLine = 1'000'000'000;
    if (!r.contains("index") || !r["index"].is_number_integer() ||
        (r["index"].is_number_unsigned() && r["index"].get<unsigned long long>() > kMaxLine) ||
        r["index"].get<long long>() < 1 || r["index"].get<long long>() > kMaxLine)
      throw FormatError(w + ".index: expected the prompt's line, an integer from 1 to " + std::to_string(kMaxLine) +
                        (r.contains("index") ? ", got " + r["index"].dump() : std::string()));
    if (!r.contains("status") || !r["status"].is_string())
      throw FormatError(w + ".status: expected \"success\" or \"failed\"");
    const long long index = r["index"].get<long long>();
    const std::string status = r["status"].get<std::string>();
    if (status != "success") {
      const std::string err = r.contains("error") && r["error"].is_string() ? r["error"].get<std::string>() : status;
      spdlog::warn("{}: prompt {} has status '{}' in M3DLayout ({}): no scene", w, index, status, err);
      ++failed;
      continue;
    }
    if (!r.contains("scene") || !r["scene"].is_object())
      throw FormatError(w + ".scene: expected an object where status is \"success\"");
    Json s = r["scene"];
    const auto names = s.find("class_names");
    if (s.contains("object_count") && names != s.end() && names->is_array() &&
        (!s["object_count"].is_number_integer() || s["object_count"].get<long long>() != static_cast<long long>(names->size())))
      throw FormatError(w + ".scene.object_count: " + s["object_count"].dump() + ", but class_names has " +
                        std::to_string(names->size()) + " entries");
    s["scene_id"] = fmt::format("{}_{:04d}", prompts, index);
    out.push_back(std::move(s));
  }
  if (failed) spdlog::warn("{}: {} of {} prompts failed in M3DLayout and have no scene", origin, failed, results.size());
  return out;
}

}  // namespace voxscene::upstream
