#include "voxscene/assets/sh3d_catalog.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/util/utf8.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

// Joins continuation lines into logical lines (raw, escapes still in place).
std::vector<std::pair<int, std::string>> logicalLines(const std::string& text) {
  std::vector<std::pair<int, std::string>> lines;
  std::string current;
  int start_line = 0, line_no = 0;
  bool continuing = false;
  std::istringstream in(text);
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    std::size_t b = raw.find_first_not_of(" \t\f");
    std::string s = b == std::string::npos ? std::string() : raw.substr(b);
    if (!continuing) {
      if (s.empty() || s[0] == '#' || s[0] == '!') continue;
      start_line = line_no;
      current.clear();
    }
    // An odd number of trailing backslashes continues the line.
    std::size_t bs = 0;
    while (bs < s.size() && s[s.size() - 1 - bs] == '\\') ++bs;
    continuing = bs % 2 == 1;
    if (continuing) s.pop_back();
    current += s;
    if (!continuing) lines.emplace_back(start_line, current);
  }
  if (continuing) lines.emplace_back(start_line, current);
  return lines;
}

// Unescapes [begin, end) of a logical line; ISO-8859-1 bytes become UTF-8.
std::string unescape(const std::string& s, std::size_t begin, std::size_t end, const std::string& where) {
  std::string out;
  for (std::size_t i = begin; i < end; ++i) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    if (c != '\\') {
      appendUtf8(out, c);
      continue;
    }
    if (++i >= end) break;
    char e = s[i];
    switch (e) {
      case 't': out += '\t'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 'f': out += '\f'; break;
      case 'u': {
        if (i + 4 >= end) throw FormatError(where + ": truncated \\u escape");
        unsigned cp = 0;
        for (int k = 1; k <= 4; ++k) {
          char h = s[i + k];
          cp <<= 4;
          if (h >= '0' && h <= '9') cp |= h - '0';
          else if (h >= 'a' && h <= 'f') cp |= h - 'a' + 10;
          else if (h >= 'A' && h <= 'F') cp |= h - 'A' + 10;
          else throw FormatError(where + ": malformed \\u escape");
        }
        i += 4;
        // Java writes characters outside the BMP as UTF-16 surrogate pairs.
        if (cp >= 0xD800 && cp < 0xDC00 && i + 6 < end && s[i + 1] == '\\' && s[i + 2] == 'u') {
          unsigned lo = std::stoul(s.substr(i + 3, 4), nullptr, 16);
          if (lo >= 0xDC00 && lo < 0xE000) {
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            i += 6;
          }
        }
        appendUtf8(out, cp);
        break;
      }
      default: appendUtf8(out, static_cast<unsigned char>(e)); break;  // \: \= \\ \#
    }
  }
  return out;
}

std::optional<float> parseFloat(const std::map<std::string, std::string>& p, const std::string& key) {
  auto it = p.find(key);
  if (it == p.end()) return std::nullopt;
  try {
    std::size_t used = 0;
    float v = std::stof(it->second, &used);
    if (!std::isfinite(v)) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

std::string get(const std::map<std::string, std::string>& p, const std::string& key) {
  auto it = p.find(key);
  return it == p.end() ? std::string() : it->second;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  std::size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

// Catalogs without a `license=` header (Kator Legaz) state it in LICENSE.TXT.
std::string licenseFromText(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.find("Creative Commons") != std::string::npos || line.find("license") != std::string::npos) {
      std::string t = trim(line);
      const std::string prefix = "These files are under the ";
      if (t.rfind(prefix, 0) == 0) t = t.substr(prefix.size());
      return t;
    }
  return {};
}

}  // namespace

std::map<std::string, std::string> parseJavaProperties(const std::string& text, const std::string& origin) {
  std::map<std::string, std::string> props;
  for (const auto& [line_no, s] : logicalLines(text)) {
    const std::string where = origin + ":" + std::to_string(line_no);
    // The key ends at the first unescaped '=', ':' or whitespace.
    std::size_t k = 0;
    while (k < s.size()) {
      if (s[k] == '\\') {
        k += 2;
        continue;
      }
      if (s[k] == '=' || s[k] == ':' || s[k] == ' ' || s[k] == '\t' || s[k] == '\f') break;
      ++k;
    }
    std::size_t key_end = std::min(k, s.size());
    std::size_t v = key_end;
    while (v < s.size() && (s[v] == ' ' || s[v] == '\t' || s[v] == '\f')) ++v;
    if (v < s.size() && (s[v] == '=' || s[v] == ':')) ++v;
    while (v < s.size() && (s[v] == ' ' || s[v] == '\t' || s[v] == '\f')) ++v;
    props[unescape(s, 0, key_end, where)] = unescape(s, v, s.size(), where);
  }
  return props;
}

std::size_t extractZipFolder(const ZipArchive& archive, const std::string& folder, const fs::path& dest) {
  const std::string prefix = folder.empty() ? std::string() : folder + "/";
  std::size_t written = 0;
  for (std::size_t i = 0; i < archive.size(); ++i) {
    const std::string name = archive.name(i);
    if (name.empty() || name.rfind(prefix, 0) != 0 || name.back() == '/') continue;
    fs::path rel = fs::path(name.substr(prefix.size())).lexically_normal();
    if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
      throw IoError(archive.path().string() + ":" + name + ": entry escapes its folder");
    const fs::path out = dest / rel;
    fs::create_directories(out.parent_path());
    const std::string bytes = archive.read(i);
    writeBytesToFile(out, bytes, out);
    ++written;
  }
  return written;
}

Sh3dCatalog readSh3dCatalog(const ZipArchive& archive) {
  const std::string kProps = "PluginFurnitureCatalog.properties";
  const std::string origin = archive.path().string() + ":" + kProps;
  if (!archive.contains(kProps)) throw FormatError(origin + ": missing (not a furniture catalog)");
  const auto props = parseJavaProperties(archive.read(kProps), origin);

  Sh3dCatalog cat;
  cat.path = archive.path();
  cat.id = get(props, "id");
  cat.name = get(props, "name");
  cat.license = get(props, "license");
  cat.provider = get(props, "provider");
  if (cat.license.empty() && archive.contains("LICENSE.TXT")) cat.license = licenseFromText(archive.read("LICENSE.TXT"));

  // Indices are 1..N in practice; gaps are tolerated by scanning every `id#N` key.
  std::vector<int> indices;
  for (const auto& [key, value] : props)
    if (key.rfind("id#", 0) == 0) {
      try {
        indices.push_back(std::stoi(key.substr(3)));
      } catch (...) {
      }
    }
  std::sort(indices.begin(), indices.end());

  for (int n : indices) {
    const std::string sfx = "#" + std::to_string(n);
    Sh3dPiece p;
    p.index = n;
    p.id = get(props, "id" + sfx);
    p.name = get(props, "name" + sfx);
    p.category = get(props, "category" + sfx);
    p.model = get(props, "model" + sfx);
    while (!p.model.empty() && p.model[0] == '/') p.model.erase(0, 1);
    p.creator = get(props, "creator" + sfx);
    p.license = get(props, "license" + sfx);
    if (p.license.empty()) p.license = cat.license;
    auto invalid = [&](const std::string& why) { cat.invalid.push_back({n, p.id, origin + ": " + why}); };
    if (p.id.empty()) {
      invalid("id" + sfx + " is empty");
      continue;
    }
    if (p.model.empty()) {
      invalid("model" + sfx + " missing");
      continue;
    }
    auto w = parseFloat(props, "width" + sfx), h = parseFloat(props, "height" + sfx),
         d = parseFloat(props, "depth" + sfx);
    if (!w || !h || !d || *w <= 0 || *h <= 0 || *d <= 0) {
      invalid("width/height/depth" + sfx + " missing, not a number or not positive");
      continue;
    }
    p.size_cm = glm::vec3(*w, *h, *d);
    p.elevation_cm = parseFloat(props, "elevation" + sfx).value_or(0.f);
    const std::string rot = get(props, "modelRotation" + sfx);
    if (!rot.empty()) {
      std::istringstream in(rot);
      float m[9];
      int k = 0;
      while (k < 9 && in >> m[k] && std::isfinite(m[k])) ++k;
      if (k != 9) {
        invalid("modelRotation" + sfx + " is not 9 finite numbers: '" + rot + "'");
        continue;
      }
      glm::mat3 r;  // glm is column-major: r[col][row]
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) r[col][row] = m[3 * row + col];
      p.model_rotation = r;
    }
    cat.pieces.push_back(std::move(p));
  }
  return cat;
}

}  // namespace voxscene
