#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "io/upstream/upstream.h"
#include "voxscene/error.h"

// ATISS / DiffuScene, PhyScene and M3DLayout: per-slot arrays (class_labels or
// class_names, translations, sizes, angles, objectness), docs/formats.md §4.
namespace voxscene::upstream {

namespace {

const NdArray& requireArray(const Fields& f, const std::string& key, const std::string& where) {
  auto it = f.find(key);
  if (it == f.end()) throw FormatError(where + ": missing key '" + key + "'");
  return it->second;
}

// `key`'s array, which must hold numbers (strings, '<U', would be read as an empty one).
const NdArray& requireNumbers(const Fields& f, const std::string& key, const std::string& where) {
  const NdArray& a = requireArray(f, key, where);
  if (a.is_text && a.count() > 0) throw FormatError(where + ": " + key + ": expected numbers, got strings");
  return a;
}

// Checks that `a` has `n` rows (n = the rows of translations) of one of `widths` values
// ([N] counts as width 1); no widths: any row shape.
void checkRows(const NdArray& a, const std::string& key, std::size_t n, const std::string& where,
               std::initializer_list<std::size_t> widths) {
  if (a.count() == 0 && n == 0) return;
  if (a.rank() == 0 || a.rows() != n)
    throw FormatError(where + ": " + key + " has " + (a.rank() ? std::to_string(a.rows()) : std::string("no")) +
                      " rows (shape " + a.shapeString() + "), translations has " + std::to_string(n));
  if (widths.size() == 0) return;
  const std::size_t w = a.rank() == 1 ? 1 : a.rowSize();
  if (a.rank() > 2 || std::find(widths.begin(), widths.end(), w) == widths.end()) {
    std::string list;
    for (std::size_t x : widths) list += (list.empty() ? "[N," : " or [N,") + std::to_string(x) + "]";
    throw FormatError(where + ": " + key + ": expected shape " + list + ", got " + a.shapeString());
  }
}

AnchorScene arrayScene(Context& ctx, const Fields& f, const std::string& scene_id) {
  const std::string where = ctx.origin + ": scene '" + scene_id + "'";
  AnchorScene s;
  s.scene_id = scene_id;
  s.room_type = resolveRoomType(f, *ctx.opt, where);
  s.height = static_cast<float>(numberField(f, "height", where).value_or(ctx.opt->height));
  const auto user = ctx.opt->floors.find(scene_id);
  s.floor = floorField(f, where).value_or(user != ctx.opt->floors.end() ? user->second : ctx.opt->floor);
  if (!s.floor.empty()) s.floor = normalisePolygon(s.floor);
  const ClassTable& table = ctx.table(s.room_type);
  const auto& classes = table.classes();

  const NdArray& t = requireNumbers(f, "translations", where);
  const std::size_t n = t.count() == 0 ? 0 : t.rows();
  checkRows(t, "translations", n, where, {3});
  const NdArray& sz = requireNumbers(f, "sizes", where);
  checkRows(sz, "sizes", n, where, {3});
  const NdArray& an = requireNumbers(f, "angles", where);
  checkRows(an, "angles", n, where, {1, 2});
  // Classes by the planner's name (class_names), or by one-hot class_labels whose
  // columns are the classes of the room type or, where the file names them, the
  // planner's names in class_label_names (MiDiffusion's object types).
  const bool use_names = ctx.fmt == AnchorFormat::kM3dLayout;
  const NdArray& cl = requireArray(f, use_names ? "class_names" : "class_labels", where);
  const NdArray* columns = f.count("class_label_names") ? &f.at("class_label_names") : nullptr;
  const bool by_name = use_names || columns;
  const NdArray* obj = nullptr;
  if (ctx.fmt == AnchorFormat::kPhyScene) {
    obj = &requireNumbers(f, "objectness", where);
    checkRows(*obj, "objectness", n, where, {1});
    checkFinite(*obj, where + ": objectness");
  }
  if (use_names) {
    checkRows(cl, "class_names", n, where, {1});
    if (n && !cl.is_text) throw FormatError(where + ": class_names: expected strings");
  } else {
    checkRows(cl, "class_labels", n, where, {});
    if (n && cl.is_text) throw FormatError(where + ": class_labels: expected numbers (one-hot rows)");
    if (n && cl.rank() > 2) throw FormatError(where + ": class_labels: expected [N,C] or [N], got " + cl.shapeString());
    if (n && columns && (cl.rank() != 2 || cl.shape[1] != columns->text.size()))
      throw FormatError(where + ": class_labels has shape " + cl.shapeString() + ", expected a column a name of " +
                        "class_label_names (" + std::to_string(columns->text.size()) + ")");
    if (n && !columns && cl.rank() == 2 && cl.shape[1] < classes.size())
      throw FormatError(where + ": class_labels has " + std::to_string(cl.shape[1]) + " columns, the " + s.room_type +
                        " vocabulary has " + std::to_string(classes.size()) + " classes");
  }

  for (std::size_t i = 0; i < n; ++i) {
    const std::string slot = "[" + std::to_string(i) + "]";
    if (obj && !(obj->num[i] < 0)) continue;  // PhyScene: an empty slot
    // Class of the slot.
    std::string cls;
    if (use_names) {
      cls = cl.text[i];  // a planner's name until the box is read, then its class
    } else if (cl.rank() == 1) {
      const double k = cl.num[i];
      if (!std::isfinite(k) || k < 0 || k >= static_cast<double>(classes.size()) || k != std::floor(k))
        throw FormatError(where + ": class_labels" + slot + ": expected a class index in [0, " +
                          std::to_string(classes.size()) + "), got " + num(k));
      cls = classes[static_cast<std::size_t>(k)];
    } else {
      const std::size_t c = cl.shape[1];
      // One-hot rows (ATISS) or raw network scores (PhyScene's saved JSON): the argmax.
      std::size_t arg = 0, low = 0;
      for (std::size_t k = 0; k < c; ++k) {
        const double x = cl.num[i * c + k];
        if (!std::isfinite(x))
          throw FormatError(where + ": class_labels" + slot + "[" + std::to_string(k) + "] is not finite");
        if (x > cl.num[i * c + arg]) arg = k;
        if (x < cl.num[i * c + low]) low = k;
      }
      if (!(cl.num[i * c + arg] > cl.num[i * c + low]))
        throw FormatError(where + ": class_labels" + slot + ": no class set (all columns equal)");
      if (columns) {
        cls = columns->text[arg];
      } else if (arg >= classes.size()) {
        spdlog::warn(
            "{}: class_labels{}: argmax at column {}, past the {} classes of {} (a 'start'/'end' column); "
            "slot dropped",
            where, slot, arg, classes.size(), s.room_type);
        continue;
      } else {
        cls = classes[arg];
      }
    }
    // The box.
    Box b;
    b.category = cls;
    const std::string obj_where = where + " slot " + slot + " (" + cls + ")";
    for (int k = 0; k < 3; ++k) {
      const double p = t.num[i * 3 + k];
      // M3DLayout's descaled half sizes may come out negative; its viewer takes abs().
      const double h = ctx.fmt == AnchorFormat::kM3dLayout ? std::abs(sz.num[i * 3 + k]) : sz.num[i * 3 + k];
      if (!std::isfinite(p))
        throw FormatError(obj_where + ": translations" + slot + "[" + std::to_string(k) + "] is not finite");
      if (!std::isfinite(h))
        throw FormatError(obj_where + ": sizes" + slot + "[" + std::to_string(k) + "] is not finite");
      if (!(h > 0))
        throw FormatError(obj_where + ": sizes" + slot + "[" + std::to_string(k) +
                          "] must be a positive half extent, got " + num(h));
      b.position[k] = static_cast<float>(p);
      b.size[k] = static_cast<float>(h);
    }
    const std::size_t aw = an.rank() == 1 ? 1 : an.rowSize();
    double angle = an.num[i * aw];
    if (aw == 2) {
      const double c = an.num[i * 2], sn = an.num[i * 2 + 1];
      if (!std::isfinite(c) || !std::isfinite(sn) || !(std::hypot(c, sn) > 1e-9))
        throw FormatError(obj_where + ": angles" + slot + ": (cos, sin) is not a finite non-zero vector");
      angle = std::atan2(sn, c);
    }
    if (!std::isfinite(angle)) throw FormatError(obj_where + ": angles" + slot + " is not finite");
    b.angle = wrapAngle(static_cast<float>(angle));
    if (by_name) {
      const std::optional<std::string> c =
          ctx.classOrDrop(table, cls, b, where, (use_names ? "class_names" : "class_labels") + slot, s);
      if (!c) continue;
      b.category = *c;
    }
    s.objects.push_back(std::move(b));
  }
  validateAnchorScene(s, &classes, ctx.origin);
  return s;
}

// Splits a batch (translations of rank 3) into per-scene Fields; scene keys are shared.
std::vector<Fields> splitBatch(const Fields& f, const std::string& where) {
  auto t = f.find("translations");
  if (t == f.end() || t->second.rank() != 3) return {f};
  const std::size_t b = t->second.shape[0];
  // A batch costs a scene per row: bound it by the data. An empty [B,0,3] (a few bytes
  // in a .npy, whatever B) would otherwise make B scenes of nothing.
  if (b > 0 && t->second.count() == 0)
    throw FormatError(where + ": translations has shape " + t->second.shapeString() +
                      ": a batch of scenes without a single slot");
  std::vector<Fields> out(b);
  for (const auto& [key, a] : f) {
    if (!kSlotKeys.count(key)) {
      for (auto& o : out) o[key] = a;
      continue;
    }
    if (a.rank() < 2 || a.shape[0] != b)
      throw FormatError(where + ": " + key + " has shape " + a.shapeString() + ", translations " +
                        t->second.shapeString() + " (a batch of " + std::to_string(b) + ")");
    for (std::size_t i = 0; i < b; ++i) out[i][key] = a.slice(i);
  }
  return out;
}

}  // namespace

std::vector<AnchorScene> arrayScenes(Context& ctx, const Fields& f, std::size_t k, const std::string& stem) {
  const std::string where = ctx.origin + ": scene " + std::to_string(k);
  const std::optional<std::string> id = textField(f, "scene_id", where);
  const std::string base = id ? *id : stem + "_" + std::to_string(k);
  const auto parts = splitBatch(f, ctx.origin + ": scene '" + base + "'");
  std::vector<AnchorScene> out;
  const bool batch = f.count("translations") && f.at("translations").rank() == 3;
  // A batch's own ids (PhyScene's `scene_ids`: one 3D-FRONT room id a batch entry); the
  // same room sampled twice gets "_<b>" after its id.
  std::vector<std::string> ids;
  if (auto it = f.find("scene_ids"); batch && it != f.end()) {
    if (!it->second.is_text || it->second.count() != parts.size())
      throw FormatError(where + ": scene_ids: expected " + std::to_string(parts.size()) +
                        " strings (one a batch entry), got shape " + it->second.shapeString());
    ids = it->second.text;
    for (std::size_t b = 0; b < ids.size(); ++b)
      if (std::count(ids.begin(), ids.end(), ids[b]) > 1) ids[b] += "_" + std::to_string(b);
  }
  for (std::size_t b = 0; b < parts.size(); ++b)
    out.push_back(arrayScene(ctx, parts[b], !ids.empty() ? ids[b] : batch ? base + "_" + std::to_string(b) : base));
  return out;
}

std::vector<AnchorScene> boxParamScenes(Context& ctx, const NdArray& a, const std::string& stem) {
  const std::string where = ctx.origin;
  checkFinite(a, where);
  if ((a.rank() != 2 && a.rank() != 3) || a.shape.back() < 8)
    throw FormatError(where + ": expected ATISS / DiffuScene bbox_params_t of shape [B, N, C+7] or [N, C+7] "
                      "(class scores, translation 3, half size 3, angle 1), got " + a.shapeString());
  const std::size_t d = a.shape.back(), c = d - 7;
  const std::size_t batches = a.rank() == 3 ? a.shape[0] : 1, n = a.shape[a.rank() - 2];
  std::vector<AnchorScene> out;
  for (std::size_t b = 0; b < batches; ++b) {
    Fields f;
    auto column = [&](std::size_t from, std::size_t width) {
      NdArray x;
      x.shape = {n, width};
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < width; ++k) x.num.push_back(a.num[(b * n + i) * d + from + k]);
      return x;
    };
    f["class_labels"] = column(0, c);
    f["translations"] = column(c, 3);
    f["sizes"] = column(c + 3, 3);
    f["angles"] = column(c + 6, 1);
    out.push_back(arrayScene(ctx, f, batches == 1 ? stem : stem + "_" + std::to_string(b)));
  }
  return out;
}

}  // namespace voxscene::upstream
