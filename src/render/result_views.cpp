#include "voxscene/render/result_views.h"

#include "voxscene/render/image.h"
#include "voxscene/render/render_input.h"
#include "voxscene/render/renderer.h"

namespace voxscene {

namespace fs = std::filesystem;

std::vector<fs::path> writeResultViews(const fs::path& dir, int size, int threads) {
  std::vector<fs::path> written;
  const std::vector<RenderScene> scenes = loadRenderScenes(dir, RenderInputOptions{});
  if (scenes.empty()) return written;
  RenderOptions ro = defaultRenderOptions();
  ro.width = ro.height = size;
  ro.threads = threads;
  std::vector<RenderView> views = {RenderView::kPersp};
  if (scenes.front().room_type == "shelf") views.push_back(RenderView::kFront);
  for (RenderView view : views) {
    const fs::path png = dir / (std::string(toString(view)) + ".png");
    writePng(png, render(scenes.front(), view, ro));
    written.push_back(png);
  }
  return written;
}

}  // namespace voxscene
