#include "voxscene/io/json_io.h"

#include <cmath>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"

namespace voxscene {

namespace {
// Line and column of a byte offset, for error messages.
std::string positionOf(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}
}  // namespace

// No voxscene file nests lists or objects more than a few levels; far deeper input
// (a few hundred KB of '[') overflows the stack in anything that recurses over it
// (nlohmann's dump for error messages, the array readers), so it is refused here.
constexpr int kMaxJsonDepth = 64;

Json parseJson(const std::string& text, const std::string& origin) {
  try {
    return Json::parse(text, [&](int depth, Json::parse_event_t, Json&) {
      if (depth >= kMaxJsonDepth)  // depth counts from 0 at the outermost value
        throw FormatError(origin + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      return true;
    });
  } catch (const Json::parse_error& e) {
    throw FormatError(origin + ": malformed JSON at " + positionOf(text, e.byte ? e.byte - 1 : 0) +
                      " (byte " + std::to_string(e.byte) + "): " + e.what());
  } catch (const Json::exception& e) {  // e.g. a number out of range (1e999)
    throw FormatError(origin + ": malformed JSON: " + e.what());
  }
}

Json readJsonFile(const std::filesystem::path& path) {
  return parseJson(readFileBytes(path), path.string());
}

void writeJsonFileAtomic(const std::filesystem::path& path, const Json& j) {
  writeFileAtomic(path, j.dump(2) + "\n");
}

const Json& requireKey(const Json& obj, const std::string& key, const std::string& where) {
  if (!obj.is_object()) throw FormatError(where + ": expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) throw FormatError(where + ": missing field '" + key + "'");
  return *it;
}

float requireFiniteFloat(const Json& v, const std::string& where) {
  if (!v.is_number()) throw FormatError(where + ": expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw FormatError(where + ": value is not finite");
  return static_cast<float>(d);
}

std::string requireString(const Json& v, const std::string& where) {
  if (!v.is_string()) throw FormatError(where + ": expected a string, got " + v.dump());
  return v.get<std::string>();
}

std::string requireString(const Json& obj, const std::string& key, const std::string& where) {
  return requireString(requireKey(obj, key, where), where + "." + key);
}

std::string requireNonEmptyString(const Json& v, const std::string& where) {
  if (!v.is_string() || v.get<std::string>().empty())
    throw FormatError(where + ": expected a non-empty string, got " + v.dump());
  return v.get<std::string>();
}

std::string requireNonEmptyString(const Json& obj, const std::string& key, const std::string& where) {
  return requireNonEmptyString(requireKey(obj, key, where), where + "." + key);
}

glm::vec3 requireVec3(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3) throw FormatError(where + ": expected [x, y, z], got " + v.dump());
  return {requireFiniteFloat(v[0], where + "[0]"), requireFiniteFloat(v[1], where + "[1]"),
          requireFiniteFloat(v[2], where + "[2]")};
}

}  // namespace voxscene
