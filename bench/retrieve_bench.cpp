// voxscene_bench_retrieve: retrieval timings on result folders (e.g. from `gt-result`)
// against an asset index, one thread. Per placed object: the query's unit shape
// (resampling + distance transform), Soft Chamfer against every asset of the catalog
// by distance-transform lookups, and against the candidates of its class by both paths
// (EDT lookups; FLANN kd-trees prebuilt per asset, query tree built per object), checking
// that the two rankings and scores are identical. Prints one JSON object on stdout.
// Times are thread CPU milliseconds (microseconds where named _us), except index_load_ms.
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <numeric>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "voxscene/config.h"
#include "voxscene/io/json_io.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/retriever.h"
#include "voxscene/retrieve/soft_chamfer.h"
#include "voxscene/voxel/vdb_io.h"

namespace fs = std::filesystem;
using namespace voxscene;
// Thread CPU time, not wall time: the benchmark machine is shared, and a preempted
// thread should not count as slow code. (Index load is wall time.)
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
};
static double msSince(double t) { return Clock::now() - t; }

int main(int argc, char** argv) {
  CLI::App app("Retrieval benchmark: EDT vs FLANN Soft Chamfer, ms per object and per candidate");
  std::string result, index_path, config;
  app.add_option("--result", result, "Folder of result folders (objects.json + layout.vdb)")->required();
  app.add_option("--index", index_path, "Asset index")->required();
  app.add_option("--config", config, "Config (default: built-in)");
  CLI11_PARSE(app, argc, argv);
  try {
    const ProjectConfig cfg = config.empty() ? ProjectConfig{} : loadConfig(config);
    const auto t_load = std::chrono::steady_clock::now();
    const AssetIndex index = AssetIndex::load(index_path, cfg);
    const double ms_load =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_load).count();
    double t = Clock::now();
    const int k = index.resolution();
    const GaussianTable table(cfg.retrieve.sigma, k);
    // FLANN trees of every asset, built once (as an index would keep them).
    t = Clock::now();
    std::vector<KdTreeShape> trees;
    trees.reserve(index.assets().size());
    for (const auto& a : index.assets()) trees.emplace_back(a.shape);
    const double ms_trees = msSince(t);

    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(result))
      if (fs::exists(e.path() / "objects.json")) dirs.push_back(e.path());
    if (fs::exists(fs::path(result) / "objects.json")) dirs = {result};
    std::sort(dirs.begin(), dirs.end());

    std::size_t objects = 0, class_candidates = 0, mismatches = 0, all_pairs = 0;
    double ms_resample = 0, ms_edt_query = 0, ms_all_edt = 0, ms_class_edt = 0, ms_class_flann = 0,
           ms_query_tree = 0;
    double sink = 0, lookups = 0, outside = 0, ms_all_pruned = 0;
    std::size_t scored_total = 0, topk_mismatches = 0;
    std::vector<const UnitShape*> all_shapes;
    for (const auto& a : index.assets()) all_shapes.push_back(&a.shape);
    for (const auto& d : dirs) {
      const Json j = readJsonFile(d / "objects.json");
      const InstanceGrid grid = readInstanceGridVdb(d / "layout.vdb");
      const Retriever retriever(index, j.at("room_type").get<std::string>(), cfg.retrieve);
      for (const auto& o : j.at("objects")) {
        if (o.at("status") != "placed") continue;
        Box box;
        const Json& b = o.contains("box") ? o["box"] : o["anchor"];
        box.position = requireVec3(b["position"], "box");
        box.size = requireVec3(b["size"], "box");
        box.angle = b["angle"].get<float>();
        // Resampling alone (occupancy), then the full query shape (with its EDT).
        t = Clock::now();
        UnitShape q = queryShapeFromGrid(grid, o["index"].get<int>() + 1, box, k);
        const double ms_q = msSince(t);
        t = Clock::now();
        std::vector<std::uint8_t> occ(q.sq_dist.size());
        for (std::size_t i = 0; i < occ.size(); ++i) occ[i] = q.sq_dist[i] == 0;
        const UnitShape q2 = UnitShape::fromOccupancy(occ, k);
        const double ms_e = msSince(t);
        ms_edt_query += ms_e;
        ms_resample += std::max(0.0, ms_q - ms_e);
        if (q.empty()) continue;
        ++objects;
        // The whole catalog, EDT lookups: every score, then the pruned exact top-k.
        t = Clock::now();
        std::vector<double> every;
        every.reserve(index.assets().size());
        for (const auto& a : index.assets()) every.push_back(softChamfer(q, a.shape, table));
        ms_all_edt += msSince(t);
        for (double v : every) sink += v;
        t = Clock::now();
        std::size_t scored = 0;
        const auto top = topSoftChamfer(q, all_shapes, cfg.retrieve.top_k, table, &scored);
        ms_all_pruned += msSince(t);
        scored_total += scored;
        {
          std::vector<int> order(every.size());
          std::iota(order.begin(), order.end(), 0);
          std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return every[a] > every[b]; });
          for (int r = 0; r < cfg.retrieve.top_k && r < static_cast<int>(order.size()); ++r)
            topk_mismatches += top[r].candidate != order[r] || top[r].score != every[order[r]];
        }
        for (const auto& a : index.assets()) {
          lookups += q.points.size() + a.shape.points.size();
          for (std::size_t w = 0; w < q.bits.size(); ++w)
            outside += __builtin_popcountll(q.bits[w] ^ a.shape.bits[w]);
        }
        all_pairs += index.assets().size();
        // The class's candidates, both paths.
        const auto& cand = retriever.candidates(o.at("category").get<std::string>());
        std::vector<double> se(cand.size()), sf(cand.size());
        t = Clock::now();
        for (std::size_t c = 0; c < cand.size(); ++c) se[c] = softChamfer(q, index.assets()[cand[c]].shape, table);
        ms_class_edt += msSince(t);
        t = Clock::now();
        const KdTreeShape qt(q);
        ms_query_tree += msSince(t);
        t = Clock::now();
        for (std::size_t c = 0; c < cand.size(); ++c) sf[c] = softChamfer(qt, trees[cand[c]], table);
        ms_class_flann += msSince(t);
        class_candidates += cand.size();
        for (std::size_t c = 0; c < cand.size(); ++c) mismatches += se[c] != sf[c];
      }
    }
    const double n = std::max<std::size_t>(objects, 1), nc = std::max<std::size_t>(class_candidates, 1);
    const nlohmann::json out = {
        {"folders", dirs.size()},
        {"objects", objects},
        {"catalog", index.assets().size()},
        {"resolution", k},
        {"index_load_ms", ms_load},
        {"flann_trees_build_ms_per_asset", ms_trees / std::max<std::size_t>(index.assets().size(), 1)},
        {"query_resample_ms", ms_resample / n},
        {"query_edt_ms", ms_edt_query / n},
        {"edt_all_catalog_ms_per_object", ms_all_edt / n},
        {"edt_us_per_candidate", 1000.0 * ms_all_edt / std::max<std::size_t>(all_pairs, 1)},
        {"ms_per_object_whole_catalog_exhaustive", (ms_resample + ms_edt_query + ms_all_edt) / n},
        {"pruned_top_k_ms_per_object", ms_all_pruned / n},
        {"pruned_scored_per_object", scored_total / n},
        {"ms_per_object_whole_catalog", (ms_resample + ms_edt_query + ms_all_pruned) / n},
        {"top_k_mismatches_vs_exhaustive", topk_mismatches},
        {"class_candidates_per_object", class_candidates / n},
        {"edt_us_per_class_candidate", 1000.0 * ms_class_edt / nc},
        {"flann_us_per_class_candidate", 1000.0 * ms_class_flann / nc},
        {"flann_query_tree_ms", ms_query_tree / n},
        {"points_per_pair", lookups / std::max<std::size_t>(all_pairs, 1)},
        {"lookups_per_pair", outside / std::max<std::size_t>(all_pairs, 1)},
        {"score_mismatches", mismatches},
        {"sink", sink}};
    std::cout << out.dump() << "\n";
    return mismatches || topk_mismatches ? 1 : 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
