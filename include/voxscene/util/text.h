// Small text helpers shared by the readers: ASCII case folding and trimming. ASCII only
// on purpose: file formats' keys, class names and extensions are ASCII, and
// std::tolower's locale must not change what a file means.
#pragma once

#include <string>

namespace voxscene {

// `s` with A-Z turned to a-z; every other byte as it was.
inline std::string asciiLower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

// `s` without leading and trailing spaces, tabs, CR and LF.
inline std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace voxscene
