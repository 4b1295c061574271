#include "voxscene/retrieve/retriever.h"

#include <cmath>
#include <set>
#include <type_traits>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

RetrievalMethod parseRetrievalMethod(const std::string& s, const std::string& where) {
  if (s == "chamfer" || s == "size") return s == "size" ? RetrievalMethod::kSize : RetrievalMethod::kChamfer;
  throw ConfigError(where + ": '" + s + "' is neither chamfer nor size");
}

DistanceBackend parseDistanceBackend(const std::string& s, const std::string& where) {
  if (s == "edt" || s == "flann") return s == "flann" ? DistanceBackend::kKdTree : DistanceBackend::kDistanceTransform;
  throw ConfigError(where + ": '" + s + "' is neither edt nor flann");
}

namespace {

const char* name(RetrievalMethod m) { return m == RetrievalMethod::kSize ? "size" : "chamfer"; }
const char* name(DistanceBackend b) { return b == DistanceBackend::kKdTree ? "flann" : "edt"; }
const char* name(AnchorStartMode m) {
  return m == AnchorStartMode::kAnchors ? "anchors" : m == AnchorStartMode::kSolved ? "solved" : "auto";
}

struct ToJson {
  Json j = Json::object();
  template <class T>
  void operator()(const char* key, const T& value) {
    if constexpr (std::is_enum_v<T>)
      j[key] = name(value);
    else
      j[key] = value;
  }
};

// Sets the fields named in `section` (RetrieveOptions::visit names) but those in `keep`;
// records which keys it knew.
struct FromJson {
  const Json& section;
  const std::string& where;
  const std::set<std::string>& keep;
  std::set<std::string> known;

  template <class T>
  void operator()(const char* key, T& value) {
    known.insert(key);
    auto it = section.find(key);
    if (it == section.end() || keep.count(key)) return;
    const std::string w = where + "." + key;
    if constexpr (std::is_same_v<T, bool>) {
      if (!it->is_boolean()) throw ConfigError(w + ": expected true or false, got " + it->dump());
      value = it->template get<bool>();
    } else if constexpr (std::is_arithmetic_v<T>) {
      if (!it->is_number() || !std::isfinite(it->template get<double>()))
        throw ConfigError(w + ": expected a number, got " + it->dump());
      value = it->template get<T>();
    } else {  // the enums, by their names
      if (!it->is_string()) throw ConfigError(w + ": expected a string, got " + it->dump());
      value = parse(it->template get<std::string>(), w, value);
    }
  }

  static RetrievalMethod parse(const std::string& s, const std::string& w, RetrievalMethod) {
    return parseRetrievalMethod(s, w);
  }
  static DistanceBackend parse(const std::string& s, const std::string& w, DistanceBackend) {
    return parseDistanceBackend(s, w);
  }
  static AnchorStartMode parse(const std::string& s, const std::string& w, AnchorStartMode) {
    try {
      return anchorStartModeFromString(s);
    } catch (const ConfigError& e) {
      throw ConfigError(w + ": " + e.what());
    }
  }
};

}  // namespace

void applyPlacementConfig(const Json& section, const std::string& where, const std::set<std::string>& keep,
                          RetrieveOptions& opt) {
  if (!section.is_object()) throw ConfigError(where + ": expected an object of placement options");
  FromJson reader{section, where, keep, {}};
  opt.visit(reader);
  for (const auto& [key, value] : section.items())
    if (!reader.known.count(key)) throw ConfigError(where + ": unknown key '" + key + "'");
}

Json retrieveOptionsRecord(const RetrieveOptions& opt) {
  ToJson now, defaults;
  RetrieveOptions copy = opt, fresh;
  copy.visit(now);
  fresh.visit(defaults);
  Json changed = Json::array();
  for (const auto& [key, value] : now.j.items())
    if (value != defaults.j.at(key)) changed.push_back(key);
  return {{"options", now.j}, {"non_default", changed}};
}

}  // namespace voxscene
