// `Json` declared without the full nlohmann/json.hpp: for headers that only name it
// (a `toJson()` declaration, a reference parameter). Definitions include json_io.h.
#pragma once

#include <nlohmann/json_fwd.hpp>

namespace voxscene {

using Json = nlohmann::json;

}  // namespace voxscene
