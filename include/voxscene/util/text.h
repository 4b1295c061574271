// Small text helpers shared by the readers and writers: ASCII case folding, trimming, and
// escaping for XML and HTML. ASCII only
// on purpose: file formats' keys, class names and extensions are ASCII, and
// std::tolower's locale must not change what a file means.
#pragma once

#include <cstddef>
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

// A library's message fit for one line of ours: the first line of `s`, control bytes as
// '?', cut to `max_bytes` with "..." (a corrupt file can make a library print megabytes).
inline std::string shortLine(const std::string& s, std::size_t max_bytes = 200) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || out.size() >= max_bytes) break;
    out += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
  }
  if (out.size() < s.size() && s.find('\n') != out.size()) out += "...";
  return out;
}

// `s` safe inside XML or HTML text and attribute values: & < > " ' as entities.
inline std::string markupEscaped(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace voxscene
