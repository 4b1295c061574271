#include "voxscene/report/html_report.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "voxscene/error.h"
#include "voxscene/eval/evaluate.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/render/image.h"
#include "voxscene/render/render_scene.h"
#include "voxscene/render/renderer.h"
#include "voxscene/util/data_dir.h"
#include "voxscene/util/text.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

constexpr const char* kThreeFiles[] = {"three.min.js", "GLTFLoader.js", "OrbitControls.js"};

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const auto b = [&](std::size_t j) { return j < bytes.size() ? static_cast<unsigned char>(bytes[j]) : 0u; };
    const unsigned v = (b(i) << 16) | (b(i + 1) << 8) | b(i + 2);
    o += k[(v >> 18) & 63];
    o += k[(v >> 12) & 63];
    o += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    o += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return o;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The anchors of a result (the planner's boxes, as `generate` got them), drawn as boxes.
RenderScene anchorScene(const ResultScene& r) {
  RenderScene rs = emptyRenderScene(r);
  for (const auto& st : r.structure) rs.addBox(st.box, st.box.category);
  for (const auto& o : r.objects) rs.addBox(o.anchor, o.category);
  return rs;
}

struct SceneRow {
  std::string scene_id, room_type, folder;
  std::size_t objects = 0, placed = 0, empty = 0, rejected = 0;
  std::optional<SceneMetrics> metrics;
  bool glb = false;
};

const char* kStyle = R"(body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1200px}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}
td:first-child,th:first-child{text-align:left}tr:hover{background:#eef}
#viewer{border:1px solid #ccc;display:inline-block;padding:4px}#viewer-title{font-size:90%;color:#555}
.row{display:flex;gap:12px;flex-wrap:wrap}figure{margin:0}figcaption{font-size:85%;color:#555;text-align:center}
img{border:1px solid #ddd}button{cursor:pointer})";

// The viewer: one WebGL canvas, a scene.glb parsed from its base64 (file:// pages cannot
// fetch), framed from its bounds. After drawing it records on <body> which scene it shows
// and how many pixels differ from the background (data-viewer-pixels), for tests.
const char* kViewer = R"(const GLB = window.VOXSCENE_GLB || {};
const canvas = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
renderer.outputEncoding = THREE.sRGBEncoding;
const world = new THREE.Scene();
world.background = new THREE.Color(0xf2f2f2);
world.add(new THREE.HemisphereLight(0xffffff, 0x777777, 1.0));
const sun = new THREE.DirectionalLight(0xffffff, 0.7);
sun.position.set(3, 6, 2);
world.add(sun);
const camera = new THREE.PerspectiveCamera(45, canvas.width / canvas.height, 0.01, 500);
const controls = new THREE.OrbitControls(camera, canvas);
let shown = null;
function draw() { renderer.render(world, camera); }
controls.addEventListener('change', draw);
function bytes(b64) {
  const s = atob(b64), a = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) a[i] = s.charCodeAt(i);
  return a.buffer;
}
function drawnPixels() {
  const gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const px = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let n = 0;
  for (let i = 0; i < px.length; i += 4)
    if (Math.abs(px[i] - px[0]) + Math.abs(px[i + 1] - px[1]) + Math.abs(px[i + 2] - px[2]) > 24) ++n;
  return n;
}
function show(k) {
  const title = document.getElementById('viewer-title');
  if (!(k in GLB)) { title.textContent = 'scene ' + k + ': no scene.glb (run retrieve)'; return; }
  new THREE.GLTFLoader().parse(bytes(GLB[k]), '', function (gltf) {
    if (shown) world.remove(shown);
    shown = gltf.scene;
    world.add(shown);
    const box = new THREE.Box3().setFromObject(shown);
    const c = box.getCenter(new THREE.Vector3()), r = Math.max(box.getSize(new THREE.Vector3()).length(), 0.5);
    camera.position.set(c.x + 0.55 * r, c.y + 0.75 * r, c.z + 0.85 * r);
    controls.target.copy(c);
    controls.update();
    draw();
    title.textContent = document.querySelector('tr[data-scene="' + k + '"] td').textContent +
                        ' (drag to orbit, wheel to zoom)';
    document.body.dataset.viewerScene = k;
    document.body.dataset.viewerPixels = drawnPixels();
  }, function (e) { document.body.dataset.viewerError = String(e); title.textContent = 'viewer: ' + e; });
}
const first = Object.keys(GLB).sort(function (a, b) { return a - b; })[0];
if (first !== undefined) show(first);
)";

}  // namespace

ReportResult writeHtmlReport(const ReportOptions& opt) {
  const std::vector<fs::path> folders = findResultFolders(opt.results);
  const fs::path three = opt.three.empty() ? dataDir() / "data" / "web" / "three" : opt.three;
  for (const char* f : kThreeFiles)
    if (!fs::is_regular_file(three / f))
      throw ConfigError("report: " + (three / f).string() +
                        " missing: the viewer needs npm's three 0.147 (scripts/setup.sh installs it into "
                        "data/web/three)");
  RenderOptions ro = defaultRenderOptions();
  ro.width = ro.height = opt.image_size;
  ro.threads = opt.threads;

  ReportResult res;
  res.scenes = folders.size();
  res.index = opt.out / "index.html";
  writeFolderAtomically(opt.out, [&](const fs::path& dir) {
    fs::create_directories(dir / "three");
    fs::create_directories(dir / "scenes");
    for (const char* f : kThreeFiles) fs::copy_file(three / f, dir / "three" / f);
    std::vector<SceneRow> rows;
    for (std::size_t k = 0; k < folders.size(); ++k) {
      const fs::path& folder = folders[k];
      const std::string key = std::to_string(k);
      const ResultScene rs = readResultObjects(folder);
      SceneRow row;
      row.scene_id = rs.scene_id;
      row.room_type = rs.room_type;
      row.folder = fs::relative(folder, opt.results).string();
      for (const auto& o : rs.objects) {
        ++row.objects;
        row.placed += o.status == ResultStatus::kPlaced;
        row.empty += o.status == ResultStatus::kEmpty;
        row.rejected += o.status == ResultStatus::kRejected;
      }
      try {
        EvaluateOptions eo;
        eo.results = folder;
        const EvaluateResult er = evaluateResults(eo);
        if (!er.scenes.empty()) row.metrics = er.scenes.front();
      } catch (const Error& e) {
        spdlog::warn("report: {}: no metrics ({})", folder.string(), e.what());
      }
      res.metrics_failed += !row.metrics;
      // Anchors and result from above, the result in perspective.
      writePng(dir / "scenes" / (key + "_anchors.png"), renderTop(anchorScene(rs), ro));
      const RenderScene result = renderSceneFromResult(folder);
      writePng(dir / "scenes" / (key + "_result.png"), renderTop(result, ro));
      writePng(dir / "scenes" / (key + "_persp.png"), renderPersp(result, ro));
      if (fs::is_regular_file(folder / "scene.glb")) {
        writeFileAtomic(dir / "scenes" / (key + "_glb.js"),
                        "(window.VOXSCENE_GLB = window.VOXSCENE_GLB || {})[" + std::to_string(k) + "] = \"" +
                            base64(readFileBytes(folder / "scene.glb")) + "\";\n");
        row.glb = true;
        ++res.with_viewer;
      }
      rows.push_back(std::move(row));
    }

    std::ostringstream h;
    h << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>voxscene report</title><style>" << kStyle
      << "</style></head>\n<body>\n<h1>voxscene report</h1>\n<p>" << rows.size() << " scenes from <code>"
      << markupEscaped(opt.results.string())
      << "</code>. Metrics as <code>voxscene evaluate</code> computes them (I_p and OR &times; 10&sup3;; R_o the "
         "share of objects out of the room; R_vo of their volume); status as <code>generate</code> left it.</p>\n"
      << "<div id=\"viewer\"><canvas id=\"view\" width=\"720\" height=\"420\"></canvas>"
         "<div id=\"viewer-title\">viewer</div></div>\n"
      << "<table id=\"scenes\"><thead><tr><th>scene</th><th>room type</th><th>objects</th><th>placed</th>"
         "<th>empty</th><th>rejected</th><th>I_p</th><th>OR</th><th>R_o</th><th>R_vo</th><th>3D</th></tr></thead>"
         "<tbody>\n";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const SceneRow& r = rows[k];
      const auto m = [&](double SceneMetrics::*f, int d) { return r.metrics ? fixed((*r.metrics).*f, d) : "-"; };
      h << "<tr data-scene=\"" << k << "\"><td><a href=\"#scene-" << k << "\">" << markupEscaped(r.scene_id)
        << "</a></td><td>" << r.room_type << "</td><td>" << r.objects << "</td><td>" << r.placed << "</td><td>"
        << r.empty << "</td><td>" << r.rejected << "</td><td>" << m(&SceneMetrics::I_p, 2) << "</td><td>"
        << m(&SceneMetrics::OR, 2) << "</td><td>" << m(&SceneMetrics::R_o, 3) << "</td><td>"
        << m(&SceneMetrics::R_vo, 3) << "</td><td>"
        << (r.glb ? "<button onclick=\"show(" + std::to_string(k) + ")\">view</button>" : std::string("-"))
        << "</td></tr>\n";
    }
    h << "</tbody></table>\n";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const SceneRow& r = rows[k];
      const std::string p = "scenes/" + std::to_string(k);
      h << "<section id=\"scene-" << k << "\"><h2>" << markupEscaped(r.scene_id) << "</h2><p><code>"
        << markupEscaped(r.folder) << "</code></p><div class=\"row\">"
        << "<figure><img src=\"" << p << "_anchors.png\"><figcaption>anchors (the planner's boxes), from above"
        << "</figcaption></figure><figure><img src=\"" << p << "_result.png\"><figcaption>result, from above"
        << "</figcaption></figure><figure><img src=\"" << p << "_persp.png\"><figcaption>result</figcaption></figure>"
        << "</div></section>\n";
    }
    for (const char* f : kThreeFiles) h << "<script src=\"three/" << f << "\"></script>\n";
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k].glb) h << "<script src=\"scenes/" << k << "_glb.js\"></script>\n";
    h << "<script>\n" << kViewer << "</script>\n</body></html>\n";
    writeFileAtomic(dir / "index.html", h.str());
  });
  return res;
}

Json toJson(const ReportResult& r) {
  return Json{{"scenes", r.scenes},
              {"with_viewer", r.with_viewer},
              {"metrics_failed", r.metrics_failed},
              {"index", r.index.string()}};
}

}  // namespace voxscene
