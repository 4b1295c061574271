#include "voxscene/eval/llm_bundle.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "voxscene/error.h"
#include "voxscene/eval/shelf_metrics.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/render/renderer.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

constexpr const char* kImageName = "front.png";

// The paper's prompt, one paragraph a criterion, LaTeX markup removed.
constexpr const char* kPromptTemplate =
    "Task: You are given a single {llm_view} render of an extracted open-front shelf/cabinet. Evaluate how well "
    "the objects are placed inside or on the shelf. This is a cabinet-level evaluation, not a whole-room "
    "evaluation; ignore the rest of the room.\n"
    "\n"
    "Rendering: The image uses semantic colors rather than realistic textures. Ignore texture, lighting, and "
    "image style. Use geometry, object categories, positions, sizes, and visible placement quality.\n"
    "\n"
    "Strict scoring: For each criterion, assign an integer score from 0 to 10 and provide a brief justification. "
    "Score 10 means the result fully meets the criterion, score 5 indicates noticeable flaws, and score 0 "
    "indicates that the aspect is absent, wrong, or contradicts the request. Critical issues such as floating "
    "objects, objects outside the shelf, hidden objects behind closed panels, severe collisions, implausible "
    "categories, or missing shelf contents should significantly lower the relevant score.\n"
    "\n"
    "Realism: Assess whether the shelf/cabinet placement is physically plausible. Good results show a visibly "
    "open shelf/cabinet with plausible shelf objects, believable object sizes, and a naturally used arrangement. "
    "Bad results include closed or visually nonsensical shelves, implausible categories, severe scale errors, "
    "floating objects, or deeply embedded objects.\n"
    "\n"
    "Layout: Assess whether objects are geometrically arranged correctly inside or on the shelf. Good results "
    "have objects supported by shelf surfaces, inside the shelf footprint, upright or reasonably oriented, not "
    "severely colliding, not outside the cabinet, and not blocking the front opening. Bad results contain "
    "floating objects, board penetration, heavy collisions, outside placement, buried objects, wrong "
    "scale/orientation, or objects invisible from the front.\n"
    "\n"
    "Completion: Assess whether the result is sufficiently populated as an open-front shelf/cabinet. Good "
    "results contain an appropriate number and variety of small objects and look intentionally arranged. Bad "
    "results are empty, nearly empty, sparse, irrelevant, or do not meaningfully populate the shelf. Do not "
    "require whole-room furniture or room-level functionality.\n"
    "\n"
    "Metadata: The prompt includes four JSON blocks: target shelf/cabinet metadata, contained/on-shelf object "
    "metadata, object semantic color mapping, and camera/render metadata. The metadata and image must be used "
    "together; objects should be counted carefully and checked for visibility, support, scale, placement, and "
    "severe collision.\n"
    "\n"
    "Coordinate conventions: The metadata is in a right-handed local coordinate system with meter units. The Y "
    "axis is up. The shelf front/opening in the rendered frame is {opening_direction} ({opening_face_name}). "
    "Object local location is the center, size is given as [x_half, y_half, z_half], and AABBs are local-frame "
    "bounds for quick checking.\n"
    "\n"
    "Return format: Return only a JSON object with three keys: realism, layout, and completion. Each key "
    "contains an integer grade and a short comment. If the image and metadata conflict, briefly mention the "
    "conflict in the relevant comment.\n";

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

// Millimetre-and-a-bit precision keeps the blocks short for the evaluator.
double round4(double v) { return std::round(v * 1e4) / 1e4 + 0.0; }  // + 0.0: no -0
Json vecJson(const glm::vec3& v) { return {round4(v.x), round4(v.y), round4(v.z)}; }
Json aabbJson(const Aabb& b) { return {{"min", vecJson(b.lo)}, {"max", vecJson(b.hi)}}; }

Aabb boundsThrough(const Mesh& m, const glm::mat4& t) {
  Aabb b;
  for (const auto& tri : m.triangles)
    for (int k = 0; k < 3; ++k) b.add(glm::vec3(t * glm::vec4(m.vertices[tri[k]], 1.f)));
  return b;
}

Json shelfBlock(const ShelfGeometry& shelf, const glm::mat4& to_local) {
  const Box& v = shelf.volume;
  // Board tops: heights of upward-facing faces, to the millimetre.
  std::set<long> tops;
  Mesh local = shelf.mesh;
  local.transform(to_local);
  for (const auto& t : local.triangles) {
    const glm::vec3 a = local.vertices[t.x], b = local.vertices[t.y], c = local.vertices[t.z];
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    if (len > 1e-12f && n.y / len > 0.999f) tops.insert(std::lround((a.y + b.y + c.y) / 3.f * 1000.f));
  }
  Json heights = Json::array();
  for (long t : tops) heights.push_back(static_cast<double>(t) / 1000.0);
  return {{"category", v.category.empty() ? "largeshelf" : v.category},
          {"location", vecJson({0.f, v.position.y, 0.f})},
          {"size", vecJson(v.size)},
          {"aabb", aabbJson(local.bounds())},
          {"opening_face", "z_max"},
          {"opening_direction", "+Z"},
          {"support_surface_heights", heights}};
}

Json objectsBlock(const ResultScene& scene, const fs::path& objects_json, const glm::mat4& to_local, float shelf_yaw) {
  std::map<fs::path, std::shared_ptr<const Mesh>> cache;
  Json list = Json::array();
  for (const ResultObject& o : scene.objects) {
    if (o.status != ResultStatus::kPlaced) continue;
    Json e = {{"index", o.index}, {"category", o.category}};
    Box box;
    Aabb aabb;
    if (o.asset && o.matrix) {
      const fs::path p = resolveResultPath(objects_json, o.asset->path);
      auto it = cache.find(p);
      if (it == cache.end()) it = cache.emplace(p, std::make_shared<const Mesh>(readObj(p))).first;
      const Mesh& raw = *it->second;
      const Aabb rb = raw.bounds();
      const glm::mat4& m = *o.matrix;
      glm::mat3 rot(m);
      for (int k = 0; k < 3; ++k) {
        const float len = glm::length(rot[k]);
        box.size[k] = 0.5f * rb.extent()[k] * len;
        if (len > 0.f) rot[k] /= len;
      }
      box.position = glm::vec3(m * glm::vec4(rb.centre(), 1.f));
      box.angle = yawFromMatrix(rot);
      aabb = boundsThrough(raw, to_local * m);
      e["model_id"] = o.asset->model_id;
    } else {
      box = o.box ? *o.box : o.anchor;
      for (const auto& c : box.corners()) aabb.add(glm::vec3(to_local * glm::vec4(c, 1.f)));
    }
    e["location"] = vecJson(glm::vec3(to_local * glm::vec4(box.position, 1.f)));
    e["size"] = vecJson(box.size);
    e["yaw"] = round4(wrapAngle(box.angle - shelf_yaw));
    e["aabb"] = aabbJson(aabb);
    list.push_back(std::move(e));
  }
  return list;
}

Json colorsBlock(const RenderScene& rs, const Palette& palette) {
  Json classes = Json::object();
  for (const auto& c : rs.class_names) classes[c] = toHex(palette.colour(c));
  return {{"categories", classes}, {"background", toHex(palette.background())}, {"floor", toHex(palette.floor())}};
}

// The window of renderer.h's front view, restated so the evaluator can map pixels to metres.
Json cameraBlock(const RenderScene& rs, const RenderOptions& ro) {
  Aabb view = rs.bounds();
  for (const auto& p : rs.floor) view.add(glm::vec3(p.x, 0.f, p.y));
  if (view.empty()) view.add(glm::vec3(0.f));
  float side = std::max(view.hi.x - view.lo.x, view.hi.y - view.lo.y);
  if (!(side > 0.f)) side = 1.f;
  const float half = (0.5f + ro.margin) * side;
  const float px = 2.f * half / static_cast<float>(std::min(ro.width, ro.height));
  const float u0 = 0.5f * (view.lo.x + view.hi.x), v0 = view.lo.y + 0.5f * side;
  const float hw = 0.5f * px * static_cast<float>(ro.width), hh = 0.5f * px * static_cast<float>(ro.height);
  return {{"image", kImageName},
          {"view", "front"},
          {"projection", "orthographic"},
          {"view_direction", {0, 0, -1}},
          {"image_right", "+X"},
          {"image_up", "+Y"},
          {"width_px", ro.width},
          {"height_px", ro.height},
          {"metres_per_pixel", round4(px)},
          {"visible_x", {round4(u0 - hw), round4(u0 + hw)}},
          {"visible_y", {round4(v0 - hh), round4(v0 + hh)}},
          {"coloring", "semantic (flat colour per category, see the colour mapping); no texture or lighting"}};
}

// One line per top-level entry (an object of the list, a key of the block): short
// enough for the prompt, still easy to read.
std::string promptJson(const Json& j) {
  if (j.is_array()) {
    if (j.empty()) return "[]";
    std::string s = "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) s += "  " + j[i].dump() + (i + 1 < j.size() ? ",\n" : "\n");
    return s + "]";
  }
  if (j.is_object()) {
    if (j.empty()) return "{}";
    std::string s = "{\n";
    std::size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i)
      s += "  " + Json(it.key()).dump() + ": " + it.value().dump() + (i + 1 < j.size() ? ",\n" : "\n");
    return s + "}";
  }
  return j.dump();
}

}  // namespace

std::string llmEvaluationPrompt(const LlmBlocks& blocks, const LlmPromptFields& fields) {
  std::string s = kPromptTemplate;
  replaceAll(s, "{llm_view}", fields.llm_view);
  replaceAll(s, "{opening_direction}", fields.opening_direction);
  replaceAll(s, "{opening_face_name}", fields.opening_face_name);
  const std::pair<const char*, const Json*> parts[] = {{"Target shelf/cabinet metadata", &blocks.shelf},
                                                       {"Contained/on-shelf object metadata", &blocks.objects},
                                                       {"Object semantic color mapping", &blocks.colors},
                                                       {"Camera/render metadata", &blocks.camera}};
  for (const auto& [title, j] : parts) s += "\n" + std::string(title) + ":\n```json\n" + promptJson(*j) + "\n```\n";
  return s;
}

fs::path writeLlmBundle(const fs::path& objects_json_or_folder, const fs::path& out_root, const LlmBundleOptions& opt) {
  const fs::path file =
      fs::is_directory(objects_json_or_folder) ? objects_json_or_folder / "objects.json" : objects_json_or_folder;
  const ResultScene scene = readResultObjects(file);
  if (scene.room_type != "shelf")
    throw ConfigError(file.string() + ": room_type " + scene.room_type + "; the LLM bundle is for shelf scenes");
  const ShelfGeometry shelf = shelfGeometryFromResult(scene, file);
  const glm::mat4 to_local = shelfFrameMatrix(shelf.volume);

  // The render, in the shelf frame so that the opening faces the camera.
  RenderScene rs = renderSceneFromResult(file);
  for (auto& v : rs.vertices) v = glm::vec3(to_local * glm::vec4(v, 1.f));
  for (auto& p : rs.floor) {
    const glm::vec3 q(to_local * glm::vec4(p.x, 0.f, p.y, 1.f));
    p = {q.x, q.z};
  }
  RenderOptions ro = defaultRenderOptions();
  ro.width = ro.height = opt.image_size;
  ro.margin = opt.margin;
  ro.threads = opt.threads;
  const Image img = renderFront(rs, ro);

  LlmBlocks blocks;
  blocks.shelf = shelfBlock(shelf, to_local);
  blocks.objects = objectsBlock(scene, file, to_local, shelf.volume.angle);
  blocks.colors = colorsBlock(rs, ro.palette);
  blocks.camera = cameraBlock(rs, ro);

  const fs::path dest = out_root / scene.scene_id;
  try {
    writeFolderAtomically(dest, [&](const fs::path& staged) {
      writePng(staged / kImageName, img);
      writeJsonFileAtomic(staged / "shelf.json", blocks.shelf);
      writeJsonFileAtomic(staged / "contained_objects.json", blocks.objects);
      writeJsonFileAtomic(staged / "semantic_colors.json", blocks.colors);
      writeJsonFileAtomic(staged / "camera.json", blocks.camera);
      writeFileAtomic(staged / "prompt.txt", llmEvaluationPrompt(blocks));
    });
  } catch (const fs::filesystem_error& e) {
    throw IoError(dest.string() + ": cannot write the LLM bundle: " + e.what());
  }
  return dest;
}

void writeLlmBundleIndex(const fs::path& out_root, const std::vector<std::string>& scene_ids) {
  std::error_code ec;
  fs::create_directories(out_root, ec);
  if (ec) throw IoError(out_root.string() + ": cannot create the LLM bundle folder: " + ec.message());
  writeJsonFileAtomic(out_root / "index.json",
                      {{"format", "voxscene-llm-bundle"}, {"version", 1}, {"scenes", scene_ids}});
}

}  // namespace voxscene
