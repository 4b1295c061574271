#include <spdlog/spdlog.h>

#include "io/upstream/upstream.h"
#include "voxscene/error.h"

// MiDiffusion's results.pkl (scripts/generate_results.py), docs/formats.md §4: a pickled
// threed_front.evaluation.ThreedFrontResults, read as data (io/pickle.h).
namespace voxscene::upstream {

namespace fs = std::filesystem;

namespace {

const PyValue& requireAttr(const PyValue& obj, const std::string& key, const std::string& where) {
  const PyValue* v = obj.attr(key);
  if (!v) throw FormatError(where + ": no attribute " + key + " (MiDiffusion's ThreedFrontResults, generate_results.py)");
  return *v;
}

std::vector<std::string> strings(const PyValue& v, const std::string& where) {
  if (v.kind != PyValue::kList && v.kind != PyValue::kTuple) throw FormatError(where + ": expected a list of strings");
  std::vector<std::string> out;
  for (const auto& x : v.items) {
    if (x->kind != PyValue::kStr) throw FormatError(where + ": expected a list of strings, found a " + x->kindName());
    out.push_back(x->s);
  }
  return out;
}

// The dataset's room-type filter ("threed_front_bedroom"), from its config or the run's.
std::optional<std::string> filterName(const PyValue& results, const PyValue& test) {
  for (const PyValue* data : {test.attr("config"), results.attr("_config") ? results.attr("_config")->get("data") : nullptr})
    if (data)
      if (const PyValue* f = data->get("filter_fn"); f && f->kind == PyValue::kStr) return f->s;
  return std::nullopt;
}

}  // namespace

std::vector<AnchorScene> miDiffusionScenes(Context& ctx, const PyValue& root) {
  const std::string& w = ctx.origin;
  if (root.kind != PyValue::kObject || root.s.find("ThreedFrontResults") == std::string::npos)
    throw FormatError(w + ": expected MiDiffusion's pickled ThreedFrontResults (scripts/generate_results.py), got a " +
                      root.kindName() + (root.s.empty() ? "" : " " + root.s));
  const PyValue& layouts = requireAttr(root, "_predicted_layouts", w);
  const PyValue& indices = requireAttr(root, "_scene_indices", w);
  const PyValue& test = requireAttr(root, "_test_dataset", w);
  if (layouts.kind != PyValue::kList) throw FormatError(w + ": _predicted_layouts: expected a list");
  if (indices.kind != PyValue::kList || indices.items.size() != layouts.items.size())
    throw FormatError(w + ": _scene_indices: expected a list of " + std::to_string(layouts.items.size()) +
                      " test-scene indices (one a layout)");
  const std::vector<std::string> types = strings(requireAttr(test, "_object_types", w + ": _test_dataset"),
                                                 w + ": _test_dataset._object_types");
  const std::vector<std::string> tags = strings(requireAttr(test, "_tags", w + ": _test_dataset"), w + ": _test_dataset._tags");
  const PyValue* base_dir = test.attr("_base_dir");
  const fs::path dataset_dir = !ctx.opt->dataset_dir.empty() ? ctx.opt->dataset_dir
                               : base_dir && base_dir->kind == PyValue::kStr ? fs::path(base_dir->s)
                                                                              : fs::path();
  const std::optional<std::string> filter = filterName(root, test);

  std::vector<AnchorScene> out;
  for (std::size_t i = 0; i < layouts.items.size(); ++i) {
    const std::string wl = w + ": _predicted_layouts[" + std::to_string(i) + "]";
    const PyValue& idx = *indices.items[i];
    if (idx.kind != PyValue::kInt || idx.i < 0 || static_cast<std::size_t>(idx.i) >= tags.size())
      throw FormatError(w + ": _scene_indices[" + std::to_string(i) + "]: expected an index into the " +
                        std::to_string(tags.size()) + " test scenes");
    // Tags are "<house id>_<room id>"; render_results.py names its pictures
    // "<i, 4 digits>_<room id>" (a room is sampled more than once).
    const std::string& tag = tags[static_cast<std::size_t>(idx.i)];
    const std::string room_id = tag.find('_') == std::string::npos ? tag : tag.substr(tag.find('_') + 1);
    const std::string scene_id = fmt::format("{:04d}_{}", i, room_id);

    const PyValue& lay = *layouts.items[i];
    if (lay.kind != PyValue::kDict) throw FormatError(wl + ": expected a dict of arrays");
    Fields f;
    for (const char* key : {"translations", "sizes", "angles"}) {
      const PyValue* a = lay.get(key);
      if (!a) throw FormatError(wl + ": missing key '" + std::string(key) + "'");
      f[key] = numpyArray(*a, wl + "." + key);
    }
    // One-hot rows over the dataset's object types: their names, matched by name.
    const PyValue* cl = lay.get("class_labels");
    if (!cl) throw FormatError(wl + ": missing key 'class_labels'");
    const NdArray labels = numpyArray(*cl, wl + ".class_labels");
    const std::size_t n = f["translations"].count() == 0 ? 0 : f["translations"].rows();
    if (n && (labels.rank() != 2 || labels.shape[0] != n || labels.shape[1] != types.size()))
      throw FormatError(wl + ".class_labels: expected [" + std::to_string(n) + "," + std::to_string(types.size()) +
                        "] (a row an object, a column an object type of _test_dataset._object_types), got " +
                        labels.shapeString());
    f["class_labels"] = labels;
    NdArray columns;
    columns.is_text = true;
    columns.shape = {types.size()};
    columns.text = types;
    f["class_label_names"] = columns;
    NdArray text;
    text.is_text = true;
    text.text = {scene_id};
    f["scene_id"] = text;
    text.text = {filter ? *filter : room_id};
    f["scene_type"] = text;
    // The floor: the user's (by scene id or room id), else the preprocessed dataset's
    // boxes.npz of the room (floor mesh and centroid), else the user's one floor.
    const auto& floors = ctx.opt->floors;
    if (floors.count(scene_id) == 0 && floors.count(room_id) == 0) {
      const fs::path npz = dataset_dir / tag / "boxes.npz";
      std::error_code ec;
      if (!dataset_dir.empty() && fs::is_regular_file(npz, ec)) {
        const Fields room = readNpz(npz);
        for (const char* key : {"floor_plan_vertices", "floor_plan_faces", "floor_plan_centroid"})
          if (room.count(key)) f[key] = room.at(key);
        if (!f.count("floor_plan_vertices")) throw FormatError(npz.string() + ": no floor_plan_vertices");
      } else if (ctx.opt->floor.empty()) {
        throw ConfigError(wl + " (" + scene_id + "): results.pkl holds no floor; it is in the preprocessed dataset, " +
                          (dataset_dir.empty() ? std::string("whose folder the file does not name")
                                               : npz.string() + ", not found") +
                          ": give the preprocessed dataset's folder (dataset_dir, holding <room tag>/boxes.npz), "
                          "a floor per scene (floors) or the room's floor (floor, e.g. a room size)");
      }
    } else if (floors.count(scene_id) == 0) {
      NdArray fl;
      fl.shape = {floors.at(room_id).size(), 2};
      for (const auto& p : floors.at(room_id)) fl.num.insert(fl.num.end(), {p.x, p.y});
      f["floor"] = fl;
    }
    for (auto& s : arrayScenes(ctx, f, i, "")) out.push_back(std::move(s));
  }
  spdlog::debug("{}: {} MiDiffusion layouts of {} test scenes", w, out.size(), tags.size());
  return out;
}

}  // namespace voxscene::upstream
