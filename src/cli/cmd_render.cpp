#include <chrono>
#include <cmath>
#include <iostream>
#include <set>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/render/render_input.h"
#include "voxscene/render/renderer.h"

namespace voxscene::cli {

Action setupRender(CLI::App& sub, const CommonOptions& common) {
  struct Args {
    std::string scene, view = "top", out, palette;
    int size = 0;
    float margin = -1.f;
    bool semantic = false, structure = false, no_boxes = false;
    RenderInputOptions input;
  };
  auto a = std::make_shared<Args>();
  sub.add_option("scene", a->scene, "3D-FRONT house JSON, result folder (or its objects.json), anchors JSON, .vdb grid or voxelize room folder, or a folder of these")
      ->required();
  sub.add_option("--view", a->view, "top | front | persp")->check(CLI::IsMember({"top", "front", "persp"}));
  sub.add_option("--out", a->out, "Output PNG (several scenes: <stem>_<scene_id>.png)")->required();
  sub.add_option("--size", a->size, "Image size in pixels (default 256; persp 512)")
      ->check(CLI::Range(16, 16384));
  sub.add_option("--margin", a->margin, "Margin as a fraction of the view extent (default 0.05)")
      ->check(finiteIn(0, 10));
  sub.add_option("--room-type", a->input.room_type, "3D-FRONT input: bedroom|livingroom|diningroom|library|shelf")
      ->check(CLI::IsMember(roomTypes()));
  sub.add_option("--future", a->input.future, "3D-FRONT input: the 3D-FUTURE-format model folder");
  sub.add_option("--room", a->input.room, "3D-FRONT / anchors input: only the room (scene) of this index (default: all)");
  sub.add_option("--palette", a->palette, "Palette JSON (default configs/palette.json)");
  sub.add_flag("--semantic", a->semantic, "persp: class colours instead of the mesh colours");
  sub.add_flag("--structure", a->structure, "Voxel grids: draw the room structure voxels too");
  sub.add_flag("--no-boxes", a->no_boxes, "Result folders: skip objects without an asset (default: draw their box)");
  return [a, &common] {
    guardOutput(a->out, OutputKind::kPng, {a->scene, a->input.future, a->palette});
    const RenderView view = parseRenderView(a->view, "--view");
    RenderOptions ro;
    ro.palette = a->palette.empty() ? Palette::load() : Palette::load(a->palette);
    const int size = a->size > 0 ? a->size : (view == RenderView::kPersp ? 512 : 256);
    ro.width = ro.height = size;
    if (a->margin >= 0.f) ro.margin = a->margin;
    ro.semantic = a->semantic;
    ro.threads = common.threads;
    a->input.grid.skip_room_structure = !a->structure;
    a->input.result.boxes_for_missing_assets = !a->no_boxes;

    spdlog::debug("render: view {}, {}", toString(view), toString(ro));
    const std::vector<std::filesystem::path> inputs = expandRenderInputs(a->scene);
    const std::filesystem::path out(a->out);
    std::set<std::string> written;
    for (const auto& input : inputs) {
      const std::vector<RenderScene> scenes = loadRenderScenes(input, a->input);
      for (std::size_t i = 0; i < scenes.size(); ++i) {
        // One scene: --out itself; several: <stem>_<scene_id>.png (or _<n> where the id is taken).
        std::filesystem::path dest = out;
        if (inputs.size() > 1 || scenes.size() > 1) {
          std::string id = scenes[i].scene_id.empty() ? std::to_string(written.size()) : scenes[i].scene_id;
          for (char& c : id)
            if (c == '/' || c == '\\') c = '_';
          if (written.count(id)) id += "_" + std::to_string(written.size());
          dest = out.parent_path() / (out.stem().string() + "_" + id + out.extension().string());
          written.insert(id);
        }
        if (dest != out) guardOutput(dest, OutputKind::kPng, {a->scene});
        const auto t0 = std::chrono::steady_clock::now();
        const Image img = render(scenes[i], view, ro);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        writePng(dest, img);
        std::cout << Json{{"out", dest.string()},   {"scene_id", scenes[i].scene_id},
                          {"view", toString(view)}, {"width", img.width},
                          {"height", img.height},   {"triangles", scenes[i].triangleCount()},
                          {"ms", std::round(ms * 100.) / 100.}}
                         .dump()
                  << "\n";
      }
    }
  };
}

}  // namespace voxscene::cli
