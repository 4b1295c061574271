#include "voxscene/eval/distribution_metrics.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/eval/image_metrics.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/render/render_input.h"
#include "voxscene/render/renderer.h"

namespace voxscene {

namespace fs = std::filesystem;

std::map<std::string, double> placedClassCounts(const std::vector<fs::path>& folders) {
  std::map<std::string, double> counts;
  for (const auto& f : folders)
    for (const auto& o : readResultObjects(f / "objects.json").objects)
      if (o.status == ResultStatus::kPlaced) counts[o.category] += 1;
  return counts;
}

std::vector<fs::path> renderTopdowns(const std::vector<fs::path>& folders, const fs::path& dir, int size,
                                     int threads) {
  fs::create_directories(dir);
  RenderOptions ro = defaultRenderOptions();
  ro.width = ro.height = size;
  ro.threads = threads;
  std::vector<fs::path> out;
  for (const auto& f : folders) {
    for (const auto& scene : loadRenderScenes(f, RenderInputOptions{})) {
      std::string id = scene.scene_id.empty() ? f.filename().string() : scene.scene_id;
      std::replace(id.begin(), id.end(), '/', '_');
      const fs::path png = dir / (id + ".png");
      writePng(png, render(scene, RenderView::kTop, ro));
      out.push_back(png);
    }
  }
  return out;
}

Json distributionMetrics(const std::vector<fs::path>& results, const std::vector<fs::path>& gt,
                         const DistributionOptions& opt) {
  Json j = Json::object();
  if (!gt.empty()) j["KL"] = categoryKl(placedClassCounts(gt), placedClassCounts(results));
  if (opt.inception.empty()) return j;

  std::vector<fs::path> real;
  if (!opt.real_pngs.empty()) {
    if (!fs::is_directory(opt.real_pngs)) throw IoError(opt.real_pngs.string() + ": not a folder of PNGs");
    for (const auto& e : fs::directory_iterator(opt.real_pngs))
      if (e.path().extension() == ".png") real.push_back(e.path());
    std::sort(real.begin(), real.end());
    if (real.empty()) throw IoError(opt.real_pngs.string() + ": no .png files");
  } else if (!gt.empty()) {
    real = renderTopdowns(gt, opt.renders / "real", opt.image_size, opt.threads);
  } else {
    throw ConfigError("evaluate: FID with an Inception network needs real images, from real_pngs or the ground truth; neither given");
  }
  const std::vector<fs::path> fake = renderTopdowns(results, opt.renders / "generated", opt.image_size, opt.threads);
  spdlog::info("evaluate: Inception features of {} generated and {} real top-down renders", fake.size(), real.size());
  const InceptionFeatures net = InceptionFeatures::load(opt.inception, opt.device);
  const FeatureRows a = net.features(fake), b = net.features(real);
  j["FID"] = frechetDistance(a, b);
  j["KID"] = kernelInceptionDistance(a, b, opt.kid_subsets, opt.kid_subset_size);
  j["fid_images"] = {{"generated", fake.size()}, {"real", real.size()}};
  j["fid_network"] = opt.inception.string();
  return j;
}

}  // namespace voxscene
