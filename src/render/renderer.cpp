#include "voxscene/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "util/embree_device.h"
#include "voxscene/error.h"

namespace voxscene {
namespace {

// The scene's triangles in an Embree BVH; released with the object.
class Bvh {
 public:
  explicit Bvh(const RenderScene& s) : scene_(rtcNewScene(embreeDevice())) {
    if (!s.triangles.empty()) {
      RTCGeometry g = rtcNewGeometry(embreeDevice(), RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), s.vertices.size()));
      for (std::size_t i = 0; i < s.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = s.vertices[i][k];
      auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), s.triangles.size()));
      for (std::size_t i = 0; i < s.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) t[3 * i + k] = static_cast<unsigned>(s.triangles[i][k]);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene_, g);
      rtcReleaseGeometry(g);
    }
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcCommitScene(scene_);
  }
  ~Bvh() { rtcReleaseScene(scene_); }
  Bvh(const Bvh&) = delete;
  Bvh& operator=(const Bvh&) = delete;

  struct Hit {
    bool hit = false;
    float t = 0.f;
    unsigned prim = 0;
    glm::vec3 ng{0.f};  // geometric normal, not normalised
  };
  Hit intersect(const glm::vec3& o, const glm::vec3& d, float tfar = std::numeric_limits<float>::infinity()) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
    rh.ray.tnear = 0.f;
    rh.ray.tfar = tfar;
    rh.ray.mask = 0xffffffffu;
    rh.ray.flags = 0;
    rh.ray.time = 0.f;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    Hit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.hit = true;
    h.t = rh.ray.tfar;
    h.prim = rh.hit.primID;
    h.ng = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
    return h;
  }
  bool occluded(const glm::vec3& o, const glm::vec3& d, float tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
    r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
    r.tnear = 0.f;
    r.tfar = tfar;
    r.mask = 0xffffffffu;
    r.flags = 0;
    r.time = 0.f;
    rtcOccluded1(scene_, &ctx, &r);
    return r.tfar < 0.f;  // Embree sets tfar to -inf on a hit
  }

 private:
  RTCScene scene_;
};

// Calls row(y) for every image row, in parallel; each row writes only its own pixels.
template <class F>
void forRows(int height, int threads, const F& row) {
  auto body = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y < r.end(); ++y) row(y);
    });
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(body);
  } else {
    body();
  }
}

// The palette colour of every scene class, looked up once (and warned about once).
std::vector<Rgb8> classColours(const RenderScene& s, const Palette& p) {
  std::vector<Rgb8> c;
  for (const auto& n : s.class_names) c.push_back(p.colour(n));
  return c;
}

Aabb floorBounds(const RenderScene& s) {
  Aabb b;
  for (const auto& p : s.floor) b.add(glm::vec3(p.x, 0.f, p.y));
  return b;
}

void checkSize(const RenderOptions& opt) {
  if (opt.width <= 0 || opt.height <= 0 || opt.width > 16384 || opt.height > 16384)
    throw ConfigError("render: image size must be 1..16384 pixels, got " + std::to_string(opt.width) + "x" +
                      std::to_string(opt.height));
  if (!(opt.margin >= 0.f) || opt.margin > 10.f) throw ConfigError("render: margin must be in [0, 10]");
}

// A square orthographic window: centre (u, v), pixel size; pixel (col, row) centre at
// u0 + (col + 0.5 - W/2) * px, v0 + (row + 0.5 - H/2) * px.
struct OrthoWindow {
  float u0, v0, px;
};
OrthoWindow squareWindow(float ulo, float uhi, float vlo, float vhi, const RenderOptions& opt) {
  float side = std::max(uhi - ulo, vhi - vlo);
  if (!(side > 0.f)) side = 1.f;
  const float half = 0.5f * side + opt.margin * side;
  return {0.5f * (ulo + uhi), 0.5f * (vlo + vhi), 2.f * half / static_cast<float>(std::min(opt.width, opt.height))};
}

}  // namespace

const char* toString(RenderView v) {
  switch (v) {
    case RenderView::kTop: return "top";
    case RenderView::kFront: return "front";
    case RenderView::kPersp: return "persp";
  }
  return "?";
}

RenderView parseRenderView(const std::string& s, const std::string& where) {
  if (s == "top") return RenderView::kTop;
  if (s == "front") return RenderView::kFront;
  if (s == "persp") return RenderView::kPersp;
  throw ConfigError(where + ": unknown view '" + s + "' (top|front|persp)");
}

RenderOptions defaultRenderOptions() {
  RenderOptions o;
  o.palette = Palette::load();
  return o;
}

std::string toString(const RenderOptions& o) {
  return std::to_string(o.width) + "x" + std::to_string(o.height) + " margin=" + std::to_string(o.margin) +
         " semantic=" + std::to_string(o.semantic) + " threads=" + std::to_string(o.threads) +
         " classes=" + std::to_string(o.palette.classes().size());
}

// One orthographic ray a pixel along `dir`, from origin(u, v) with (u, v) the pixel's
// centre in window `w`; v grows down the image when `v_down` (the top view's z) and up
// otherwise (the front view's y). A pixel whose ray misses takes miss(u, v).
template <class Origin, class Miss>
Image castOrtho(const RenderScene& scene, const RenderOptions& opt, const OrthoWindow& w, bool v_down,
                const glm::vec3& dir, const Origin& origin, const Miss& miss) {
  const Bvh bvh(scene);
  const std::vector<Rgb8> colours = classColours(scene, opt.palette);
  Image img(opt.width, opt.height);
  forRows(opt.height, opt.threads, [&](int row) {
    const float dv = (static_cast<float>(row) + 0.5f - 0.5f * opt.height) * w.px;
    const float v = v_down ? w.v0 + dv : w.v0 - dv;
    for (int col = 0; col < opt.width; ++col) {
      const float u = w.u0 + (static_cast<float>(col) + 0.5f - 0.5f * opt.width) * w.px;
      const Bvh::Hit h = bvh.intersect(origin(u, v), dir);
      img.set(col, row, h.hit ? colours[scene.triangle_class[h.prim]] : miss(u, v));
    }
  });
  return img;
}

Image renderTop(const RenderScene& scene, const RenderOptions& opt) {
  checkSize(opt);
  const Aabb geo = scene.bounds();
  Aabb view = scene.floor.empty() ? geo : floorBounds(scene);
  if (view.empty()) view.add(glm::vec3(0.f));
  const OrthoWindow w = squareWindow(view.lo.x, view.hi.x, view.lo.z, view.hi.z, opt);
  const float top = std::max(geo.empty() ? 0.f : geo.hi.y, scene.height) + 1.f;
  return castOrtho(
      scene, opt, w, true, {0.f, -1.f, 0.f}, [&](float x, float z) { return glm::vec3(x, top, z); },
      [&](float x, float z) {
        return !scene.floor.empty() && pointInPolygon(scene.floor, {x, z}) ? opt.palette.floor()
                                                                           : opt.palette.background();
      });
}

Image renderFront(const RenderScene& scene, const RenderOptions& opt) {
  checkSize(opt);
  Aabb view = scene.bounds();
  if (!scene.floor.empty()) {
    const Aabb f = floorBounds(scene);
    view.add(f);
  }
  if (view.empty()) view.add(glm::vec3(0.f));
  OrthoWindow w = squareWindow(view.lo.x, view.hi.x, view.lo.y, view.hi.y, opt);
  // Wide scenes (rooms): the bottom of the window one margin below the lowest point
  // instead of centring, so the image is not half ground. Tall ones are unchanged.
  float side = std::max(view.hi.x - view.lo.x, view.hi.y - view.lo.y);
  if (!(side > 0.f)) side = 1.f;
  w.v0 = view.lo.y + 0.5f * side;
  const float front = view.hi.z + 1.f;
  return castOrtho(
      scene, opt, w, false, {0.f, 0.f, -1.f}, [&](float x, float y) { return glm::vec3(x, y, front); },
      [&](float, float y) { return !scene.floor.empty() && y < 0.f ? opt.palette.floor() : opt.palette.background(); });
}

Image renderPersp(const RenderScene& scene, const RenderOptions& opt) {
  checkSize(opt);
  const Bvh bvh(scene);
  const std::vector<Rgb8> colours = classColours(scene, opt.palette);
  const bool semantic = opt.semantic || !scene.has_diffuse;
  std::vector<glm::vec3> class_linear;
  for (const Rgb8 c : colours) class_linear.push_back(srgbToLinear(c));

  // What the camera must see: the geometry and the floor.
  Aabb box = scene.bounds();
  const bool has_floor = !scene.floor.empty();
  if (has_floor) box.add(floorBounds(scene));
  if (box.empty()) box.add(glm::vec3(0.f));
  const glm::vec3 ext = glm::max(box.extent(), glm::vec3(1e-3f));
  const glm::vec3 centre = box.centre();
  const float r = 0.5f * std::sqrt(ext.x * ext.x + ext.z * ext.z);
  // Rooms: above the front-left corner (-X, +Z), looking down at the centre. Shelves
  // (and scenes without a floor): from the front, 30 degrees to the left and a little
  // above, since a corner view of a thin shelf shows only its side.
  const bool shelf_like = scene.room_type == "shelf" || !has_floor;
  glm::vec3 eye;
  if (shelf_like) {
    const float rs = 0.5f * std::max(ext.x, ext.y);
    eye = centre + glm::vec3(-0.5f, 0.f, 0.8660254f) * (3.f * rs) + glm::vec3(0.f, 1.2f * rs, 0.f);
  } else {
    const glm::vec3 corner_dir = glm::normalize(glm::vec3(-ext.x, 0.f, ext.z));
    eye = centre + corner_dir * (1.5f * r) + glm::vec3(0.f, 1.2f * r + 0.5f * ext.y, 0.f);
  }
  const glm::vec3 target = centre - glm::vec3(0.f, 0.15f * ext.y, 0.f);
  const glm::vec3 fwd = glm::normalize(target - eye);
  const glm::vec3 right = glm::normalize(glm::cross(fwd, glm::vec3(0.f, 1.f, 0.f)));
  const glm::vec3 up = glm::cross(right, fwd);
  // An off-centre window just wide enough for the 8 corners of `box` (so the room
  // fills the frame whatever the camera's pitch).
  const float aspect = static_cast<float>(opt.width) / static_cast<float>(opt.height);
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p((i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y, (i & 4) ? box.hi.z : box.lo.z);
    const glm::vec3 q = p - eye;
    const float depth = std::max(glm::dot(q, fwd), 1e-3f);
    const glm::vec2 uv(glm::dot(q, right) / depth, glm::dot(q, up) / depth);
    lo = glm::min(lo, uv);
    hi = glm::max(hi, uv);
  }
  const glm::vec2 win_c = 0.5f * (lo + hi);
  const float tan_half = 1.06f * std::max(0.5f * (hi.y - lo.y), 0.5f * (hi.x - lo.x) / aspect) + 1e-4f;

  const glm::vec3 light = glm::normalize(glm::vec3(-0.35f, 1.f, 0.55f));
  const float ambient = 0.35f, key = 0.65f;
  const glm::vec3 floor_lin = srgbToLinear(opt.palette.floor());
  const glm::vec3 bg_lin = srgbToLinear(opt.palette.background());
  const float eps = 1e-4f * std::max(ext.x, std::max(ext.y, ext.z)) + 1e-5f;
  constexpr int kSub = 2;  // 2x2 samples a pixel

  auto shade = [&](const glm::vec3& dir) -> glm::vec3 {
    const Bvh::Hit h = bvh.intersect(eye, dir);
    // The floor plane y = 0, where it lies inside the polygon and before the hit.
    float t_floor = -1.f;
    if (has_floor && dir.y < 0.f) {
      const float t = -eye.y / dir.y;
      const glm::vec3 p = eye + t * dir;
      if (t > 0.f && pointInPolygon(scene.floor, {p.x, p.z})) t_floor = t;
    }
    glm::vec3 albedo, n, p;
    if (h.hit && (t_floor < 0.f || h.t < t_floor)) {
      albedo = semantic ? class_linear[scene.triangle_class[h.prim]] : scene.triangle_colour[h.prim];
      n = glm::normalize(h.ng);
      if (glm::dot(n, dir) > 0.f) n = -n;  // two-sided
      p = eye + h.t * dir;
    } else if (t_floor > 0.f) {
      albedo = floor_lin;
      n = {0.f, 1.f, 0.f};
      p = eye + t_floor * dir;
    } else {
      return bg_lin;
    }
    const float ndl = glm::dot(n, light);
    float lit = 0.f;
    if (ndl > 0.f && !bvh.occluded(p + n * eps, light, std::numeric_limits<float>::infinity())) lit = ndl;
    return albedo * (ambient + key * lit);
  };

  Image img(opt.width, opt.height);
  forRows(opt.height, opt.threads, [&](int row) {
    for (int col = 0; col < opt.width; ++col) {
      glm::vec3 sum(0.f);
      for (int sy = 0; sy < kSub; ++sy)
        for (int sx = 0; sx < kSub; ++sx) {
          const float u = win_c.x + ((col + (sx + 0.5f) / kSub) / opt.width * 2.f - 1.f) * tan_half * aspect;
          const float v = win_c.y + (1.f - (row + (sy + 0.5f) / kSub) / opt.height * 2.f) * tan_half;
          sum += shade(glm::normalize(fwd + u * right + v * up));
        }
      img.set(col, row, linearToSrgb(sum / float(kSub * kSub)));
    }
  });
  return img;
}

Image render(const RenderScene& scene, RenderView view, const RenderOptions& opt) {
  switch (view) {
    case RenderView::kTop: return renderTop(scene, opt);
    case RenderView::kFront: return renderFront(scene, opt);
    case RenderView::kPersp: return renderPersp(scene, opt);
  }
  throw ConfigError("render: unknown view");
}

}  // namespace voxscene
