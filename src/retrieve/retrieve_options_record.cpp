#include "voxscene/retrieve/retriever.h"

#include <type_traits>

#include "voxscene/io/json_io.h"

namespace voxscene {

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

}  // namespace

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
