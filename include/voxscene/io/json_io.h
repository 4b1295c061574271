// JSON files with errors that name the file and the position, and atomic writes.
#pragma once

#include <filesystem>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "voxscene/io/json_fwd.h"

namespace voxscene {

// Parses a JSON file. Throws IoError if unreadable, FormatError naming the file,
// line and column on a syntax error.
Json readJsonFile(const std::filesystem::path& path);
// Parses JSON text; `origin` names it in errors.
Json parseJson(const std::string& text, const std::string& origin);

// Writes `j` (pretty, 2 spaces) to a temporary file beside `path`, then renames it.
void writeJsonFileAtomic(const std::filesystem::path& path, const Json& j);

// Typed access with errors naming the file and the JSON path ("furniture[3].jid").
// Throws FormatError when missing or of the wrong type.
const Json& requireKey(const Json& obj, const std::string& key, const std::string& where);
float requireFiniteFloat(const Json& v, const std::string& where);
// A string: "<where>: expected a string, got <v>" otherwise; the NonEmpty forms refuse ""
// too. With a key: obj[key], named "<where>.<key>" (missing: requireKey's error).
std::string requireString(const Json& v, const std::string& where);
std::string requireString(const Json& obj, const std::string& key, const std::string& where);
std::string requireNonEmptyString(const Json& v, const std::string& where);
std::string requireNonEmptyString(const Json& obj, const std::string& key, const std::string& where);
glm::vec3 requireVec3(const Json& v, const std::string& where);

}  // namespace voxscene
