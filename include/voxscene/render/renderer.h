// Ray-cast renders of a RenderScene (Embree underneath):
//  - top: the orthographic top-down semantic view used for FID (paper, Evaluation):
//    rays straight down (-Y), one flat palette colour per class of the first hit, the
//    floor polygon in the floor colour, outside it the background colour. Image right
//    = +X, image down = +Z. The view is the square around the floor's bounding box (or
//    the geometry's where there is no floor), grown by `margin` on every side, same
//    scale in x and z. Deterministic: the pixels depend only on the scene and options.
//  - front: orthographic from +Z looking along -Z (image right +X, up +Y) over the
//    geometry's x–y bounds (square, margin; a wide scene's window starts one margin
//    below its lowest point), semantic colours, background elsewhere (floor colour
//    below y = 0 where the scene has a floor). The view of the paper's shelf LLM assessment.
//  - persp: a shaded perspective preview: camera above a front-left corner looking at
//    the room centre, Lambert shading (key light with shadows + ambient), mesh diffuse
//    colours (or class colours when `semantic`), the floor polygon as a grey floor.
#pragma once

#include <string>

#include "voxscene/render/image.h"
#include "voxscene/render/palette.h"
#include "voxscene/render/render_scene.h"

namespace voxscene {

enum class RenderView { kTop, kFront, kPersp };
const char* toString(RenderView v);
// "top" | "front" | "persp"; throws ConfigError otherwise.
RenderView parseRenderView(const std::string& s, const std::string& where = "view");

struct RenderOptions {
  int width = 256, height = 256;  // pixels (top/front are square views: width used for both scales)
  float margin = 0.05f;           // fraction of the larger view extent added on every side
  bool semantic = false;          // persp: class colours instead of the diffuse colours
  int threads = 0;                // <= 0: all hardware threads (the result does not depend on it)
  // Colours of top/front (and persp when semantic). Default-constructed it has no
  // classes (all drawn in the fallback grey): take defaultRenderOptions() or Palette::load().
  Palette palette;
};

// The defaults with the palette of configs/palette.json.
RenderOptions defaultRenderOptions();
// One line, for logs: "256x256 margin=0.05 semantic=0 threads=0 classes=50".
std::string toString(const RenderOptions& o);

Image renderTop(const RenderScene& scene, const RenderOptions& opt);
Image renderFront(const RenderScene& scene, const RenderOptions& opt);
Image renderPersp(const RenderScene& scene, const RenderOptions& opt);
Image render(const RenderScene& scene, RenderView view, const RenderOptions& opt);

}  // namespace voxscene
