#include "voxscene/io/upstream_anchors.h"

#include <spdlog/spdlog.h>
#include <zip.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/util/limits.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {


std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// ---------------------------------------------------------------------------------
// Arrays: what a .npy entry or a JSON value of a scene holds, row-major.

struct Array {
  std::vector<std::size_t> shape;  // empty: a scalar
  std::vector<double> num;         // numeric arrays
  std::vector<std::string> text;   // string arrays
  bool is_text = false;

  std::size_t rank() const { return shape.size(); }
  std::size_t count() const { return is_text ? text.size() : num.size(); }
  // Rows (first dimension; 1 for a scalar) and the values a row.
  std::size_t rows() const { return shape.empty() ? 1 : shape[0]; }
  std::size_t rowSize() const {
    std::size_t n = 1;
    for (std::size_t i = 1; i < shape.size(); ++i) n *= shape[i];
    return n;
  }
  std::string shapeString() const {
    std::string s = "[";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
    return s + "]";
  }
  // Row `b` of the first dimension (a batch slice).
  Array slice(std::size_t b) const {
    Array a;
    a.is_text = is_text;
    a.shape.assign(shape.begin() + 1, shape.end());
    const std::size_t n = rowSize();
    if (is_text)
      a.text.assign(text.begin() + b * n, text.begin() + (b + 1) * n);
    else
      a.num.assign(num.begin() + b * n, num.begin() + (b + 1) * n);
    return a;
  }
};

using Fields = std::map<std::string, Array>;  // one scene's arrays, by key

// The keys read from a scene (JSON keys or .npz entries "<key>.npy"); others are ignored.
const std::vector<std::string> kSceneKeys = {"class_labels",     "class_names",  "translations", "sizes",
                                             "angles",           "objectness",   "scene_id",     "room_type",
                                             "scene_type",       "height",       "floor",        "floor_plan_vertices",
                                             "floor_plan_faces", "px_per_metre", "room_size"};
// Per-slot keys: split along with `translations` when a scene is a batch.
const std::set<std::string> kSlotKeys = {"class_labels", "class_names", "translations",
                                         "sizes",        "angles",      "objectness"};

// ---------------------------------------------------------------------------------
// .npy: magic, version, a Python-literal header dict, raw little-endian data.

struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

class HeaderParser {
 public:
  HeaderParser(const std::string& s, const std::string& where) : s_(s), where_(where) {}

  NpyHeader parse() {
    NpyHeader h;
    bool has_descr = false, has_order = false, has_shape = false;
    expect('{');
    while (true) {
      skipSpace();
      if (peek() == '}') break;
      const std::string key = quoted();
      expect(':');
      skipSpace();
      if (key == "descr") {
        if (peek() != '\'' && peek() != '"')
          fail("'descr' is not a plain dtype string (structured arrays are not supported)");
        h.descr = quoted();
        has_descr = true;
      } else if (key == "fortran_order") {
        h.fortran_order = boolean();
        has_order = true;
      } else if (key == "shape") {
        h.shape = tuple();
        has_shape = true;
      } else {
        fail("unknown header key '" + key + "'");
      }
      skipSpace();
      if (peek() == ',') ++i_;
    }
    if (!has_descr || !has_order || !has_shape) fail("header lacks 'descr', 'fortran_order' or 'shape'");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(where_ + ": bad .npy header (" + what + "): " + s_);
  }
  void skipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void expect(char c) {
    skipSpace();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string quoted() {
    skipSpace();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted string");
    const std::size_t end = s_.find(q, i_ + 1);
    if (end == std::string::npos) fail("unterminated string");
    std::string out = s_.substr(i_ + 1, end - i_ - 1);
    i_ = end + 1;
    return out;
  }
  bool boolean() {
    if (s_.compare(i_, 4, "True") == 0) {
      i_ += 4;
      return true;
    }
    if (s_.compare(i_, 5, "False") == 0) {
      i_ += 5;
      return false;
    }
    fail("'fortran_order' is not True or False");
  }
  std::vector<std::size_t> tuple() {
    expect('(');
    std::vector<std::size_t> out;
    while (true) {
      skipSpace();
      if (peek() == ')') {
        ++i_;
        return out;
      }
      if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("'shape' is not a tuple of integers");
      std::size_t v = 0;
      while (std::isdigit(static_cast<unsigned char>(peek()))) {
        v = v * 10 + static_cast<std::size_t>(peek() - '0');
        if (v > (std::size_t(1) << 40)) fail("'shape' dimension too large");
        ++i_;
      }
      out.push_back(v);
      skipSpace();
      if (peek() == ',')
        ++i_;
      else if (peek() != ')')
        fail("'shape' is not a tuple of integers");
    }
  }

  const std::string& s_;
  std::string where_;
  std::size_t i_ = 0;
};

template <typename T>
T loadLe(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // the host is little-endian (x86-64, aarch64)
  return v;
}

double halfToDouble(std::uint16_t h) {
  const int e = (h >> 10) & 0x1f, m = h & 0x3ff;
  const double sign = (h & 0x8000) ? -1.0 : 1.0;
  if (e == 0) return sign * std::ldexp(m, -24);
  if (e == 31) return m ? std::nan("") : sign * HUGE_VAL;
  return sign * std::ldexp(m + 1024, e - 25);
}

// UTF-32 code point -> UTF-8.
void appendUtf8(std::string& s, std::uint32_t c) {
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (c >> 18));
    s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
}

Array parseNpy(const std::string& bytes, const std::string& where) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 10 || std::memcmp(b, "\x93NUMPY", 6) != 0)
    throw FormatError(where + ": bad .npy header (no \\x93NUMPY magic)");
  const int major = b[6];
  std::size_t header_len = 0, data_start = 0;
  if (major == 1) {
    header_len = loadLe<std::uint16_t>(b + 8);
    data_start = 10 + header_len;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw FormatError(where + ": bad .npy header (truncated)");
    header_len = loadLe<std::uint32_t>(b + 8);
    data_start = 12 + header_len;
  } else {
    throw FormatError(where + ": bad .npy header (version " + std::to_string(major) + "." + std::to_string(b[7]) +
                      ", expected 1, 2 or 3)");
  }
  if (data_start > bytes.size()) throw FormatError(where + ": bad .npy header (header runs past the end)");
  const std::string header = bytes.substr(data_start - header_len, header_len);
  const NpyHeader h = HeaderParser(header, where).parse();
  if (h.fortran_order) throw FormatError(where + ": fortran_order arrays are not supported (save in C order)");

  // dtype: byte order, kind, item size.
  const std::string& d = h.descr;
  if (d.size() < 3 || (d[0] != '<' && d[0] != '|' && d[0] != '='))
    throw FormatError(where + ": unsupported dtype '" + d + "' (little-endian numbers or strings only)");
  const char kind = d[1];
  const std::string size_text = d.substr(2);
  if (size_text.empty() || !std::all_of(size_text.begin(), size_text.end(),
                                        [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    throw FormatError(where + ": unsupported dtype '" + d + "'");
  // Six digits: a string of a million characters is already no class name (and stoul
  // would throw out_of_range past 20).
  if (size_text.size() > 6) throw FormatError(where + ": unsupported dtype '" + d + "' (item size too large)");
  const std::size_t item = static_cast<std::size_t>(std::stoul(size_text));
  const bool known = (kind == 'f' && (item == 2 || item == 4 || item == 8)) ||
                     ((kind == 'i' || kind == 'u') && (item == 1 || item == 2 || item == 4 || item == 8)) ||
                     (kind == 'b' && item == 1) || (kind == 'U' && item > 0);
  if (!known) throw FormatError(where + ": unsupported dtype '" + d + "'");

  Array a;
  a.shape = h.shape;
  // The element count, checked against the items the data holds as it is multiplied:
  // dimensions of up to 2^40 each overflow a plain product (to 0, passing the check).
  const std::size_t item_bytes = kind == 'U' ? 4 * item : item;
  const std::size_t capacity = (bytes.size() - data_start) / item_bytes;
  const bool has_zero = std::find(h.shape.begin(), h.shape.end(), std::size_t(0)) != h.shape.end();
  std::size_t n = has_zero ? 0 : 1;
  for (std::size_t s : h.shape)
    if (!has_zero) n = n > capacity / s ? capacity + 1 : n * s;  // capacity + 1: more than the data holds
  if (n > capacity)
    throw FormatError(where + ": .npy data is shorter than its header's shape " + a.shapeString() + " of " + d);
  const unsigned char* p = b + data_start;
  if (kind == 'U') {
    a.is_text = true;
    a.text.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::string s;
      for (std::size_t k = 0; k < item; ++k) {
        const std::uint32_t c = loadLe<std::uint32_t>(p + (i * item + k) * 4);
        if (c == 0) break;
        appendUtf8(s, c);
      }
      a.text[i] = std::move(s);
    }
    return a;
  }
  a.num.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* q = p + i * item;
    double v = 0;
    if (kind == 'f')
      v = item == 2 ? halfToDouble(loadLe<std::uint16_t>(q)) : item == 4 ? loadLe<float>(q) : loadLe<double>(q);
    else if (kind == 'b')
      v = *q ? 1.0 : 0.0;
    else if (kind == 'i')
      v = item == 1   ? static_cast<double>(static_cast<std::int8_t>(*q))
          : item == 2 ? loadLe<std::int16_t>(q)
          : item == 4 ? loadLe<std::int32_t>(q)
                      : static_cast<double>(loadLe<std::int64_t>(q));
    else
      v = item == 1   ? *q
          : item == 2 ? loadLe<std::uint16_t>(q)
          : item == 4 ? loadLe<std::uint32_t>(q)
                      : static_cast<double>(loadLe<std::uint64_t>(q));
    a.num[i] = v;
  }
  return a;
}

// An entry's sizes are the zip directory's word, and a damaged one can claim gigabytes
// from a few bytes: refuse a size the archive cannot hold before allocating it. numpy
// writes entries stored (np.savez: size = compressed size) or deflated
// (np.savez_compressed: at most 1032:1).
void checkEntrySize(const zip_stat_t& st, std::uintmax_t archive_bytes, const std::string& where) {
  if (!(st.valid & ZIP_STAT_COMP_SIZE) || !(st.valid & ZIP_STAT_COMP_METHOD))
    throw FormatError(where + ": the zip directory gives no compressed size or method");
  if (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE)
    throw FormatError(where + ": compression method " + std::to_string(st.comp_method) +
                      " is not supported (numpy writes entries stored or deflated)");
  const zip_uint64_t most = st.comp_method == ZIP_CM_STORE ? st.comp_size : st.comp_size * 1032 + 1032;
  if (st.comp_size > archive_bytes || st.size > most)
    throw FormatError(where + ": corrupt zip: the directory claims " + std::to_string(st.size) + " bytes from " +
                      std::to_string(st.comp_size) + " compressed (" +
                      (st.comp_method == ZIP_CM_STORE ? "stored" : "deflated") + ") in a " +
                      std::to_string(archive_bytes) + "-byte file");
}

// The scene keys of a .npz (a zip of "<key>.npy" entries).
Fields readNpz(const fs::path& path) {
  const std::string origin = path.string();
  int err = 0;
  zip_t* z = zip_open(origin.c_str(), ZIP_RDONLY, &err);
  if (!z) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, err);
    const std::string msg = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    throw FormatError(origin + ": not a readable .npz (zip): " + msg);
  }
  struct Closer {
    zip_t* z;
    ~Closer() { zip_discard(z); }
  } closer{z};

  std::error_code ec;
  const std::uintmax_t archive_bytes = fs::file_size(path, ec);
  if (ec) throw IoError(origin + ": cannot read: " + ec.message());
  Fields f;
  for (const std::string& key : kSceneKeys) {
    const std::string entry = key + ".npy";
    const zip_int64_t index = zip_name_locate(z, entry.c_str(), 0);
    if (index < 0) continue;
    const std::string where = origin + ":" + entry;
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z, static_cast<zip_uint64_t>(index), 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE))
      throw FormatError(where + ": cannot stat the zip entry: " + zip_strerror(z));
    if (st.size > (zip_uint64_t(1) << 32)) throw FormatError(where + ": entry too large");
    checkEntrySize(st, archive_bytes, where);
    zip_file_t* zf = zip_fopen_index(z, static_cast<zip_uint64_t>(index), 0);
    if (!zf) throw FormatError(where + ": cannot open the zip entry: " + zip_strerror(z));
    std::string bytes(static_cast<std::size_t>(st.size), '\0');
    const zip_int64_t got = bytes.empty() ? 0 : zip_fread(zf, bytes.data(), bytes.size());
    // libzip checks an entry's CRC-32 only when a read reaches its end: read once more.
    char past_end = 0;
    const zip_int64_t more = got < 0 ? 0 : zip_fread(zf, &past_end, 1);
    zip_fclose(zf);
    if (got < 0 || static_cast<zip_uint64_t>(got) != st.size) throw FormatError(where + ": short read (corrupt zip?)");
    if (more != 0) throw FormatError(where + ": CRC-32 mismatch or trailing data (corrupt zip entry)");
    f[key] = parseNpy(bytes, where);
  }
  return f;
}

// ---------------------------------------------------------------------------------
// JSON values as Arrays: numbers, strings, booleans, and rectangular nested lists of them.

void flattenJson(const Json& v, std::size_t depth, Array& a, const std::string& where) {
  if (v.is_array()) {
    if (depth == a.shape.size()) {
      if (!a.num.empty() || !a.text.empty()) throw FormatError(where + ": ragged nested lists");
      a.shape.push_back(v.size());
    } else if (depth > a.shape.size() || a.shape[depth] != v.size()) {
      throw FormatError(where + ": ragged nested lists (not an N x ... array)");
    }
    for (std::size_t i = 0; i < v.size(); ++i) flattenJson(v[i], depth + 1, a, where + "[" + std::to_string(i) + "]");
    return;
  }
  if (depth != a.shape.size()) throw FormatError(where + ": ragged nested lists (not an N x ... array)");
  if (v.is_string()) {
    if (!a.num.empty()) throw FormatError(where + ": strings mixed with numbers");
    a.is_text = true;
    a.text.push_back(v.get<std::string>());
  } else if (v.is_number() || v.is_boolean()) {
    if (a.is_text) throw FormatError(where + ": numbers mixed with strings");
    a.num.push_back(v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>());
  } else {
    throw FormatError(where + ": expected a number, got " + v.dump());
  }
}

Array arrayFromJson(const Json& v, const std::string& where) {
  Array a;
  flattenJson(v, 0, a, where);
  return a;
}

// ---------------------------------------------------------------------------------
// Scenes of a JSON file: one object, a list, or {"scenes": [...]} with inherited keys.

std::vector<Json> jsonScenes(const Json& j, const std::string& origin) {
  std::vector<Json> out;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_object()) throw FormatError(origin + ": [" + std::to_string(i) + "]: expected a scene object");
      out.push_back(j[i]);
    }
  } else if (j.is_object() && j.contains("scenes")) {
    const Json& list = j["scenes"];
    if (!list.is_array()) throw FormatError(origin + ": scenes: expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_object())
        throw FormatError(origin + ": scenes[" + std::to_string(i) + "]: expected a scene object");
      Json s = list[i];
      for (auto it = j.begin(); it != j.end(); ++it)
        if (it.key() != "scenes" && !s.contains(it.key())) s[it.key()] = it.value();
      out.push_back(std::move(s));
    }
  } else if (j.is_object()) {
    out.push_back(j);
  } else {
    throw FormatError(origin + ": expected a scene object, a list of them, or {\"scenes\": [...]}");
  }
  return out;
}

Fields fieldsFromJson(const Json& s, const std::string& where) {
  Fields f;
  for (const std::string& key : kSceneKeys)
    if (s.contains(key) && !s[key].is_null()) f[key] = arrayFromJson(s[key], where + ": " + key);
  return f;
}

// ---------------------------------------------------------------------------------
// Scene-level keys.

std::optional<std::string> textField(const Fields& f, const std::string& key, const std::string& where) {
  auto it = f.find(key);
  if (it == f.end()) return std::nullopt;
  if (!it->second.is_text || it->second.count() != 1 || it->second.text[0].empty())
    throw FormatError(where + ": " + key + ": expected one non-empty string");
  return it->second.text[0];
}

std::optional<double> numberField(const Fields& f, const std::string& key, const std::string& where) {
  auto it = f.find(key);
  if (it == f.end()) return std::nullopt;
  if (it->second.is_text || it->second.count() != 1) throw FormatError(where + ": " + key + ": expected one number");
  const double v = it->second.num[0];
  if (!std::isfinite(v)) throw FormatError(where + ": " + key + " is not finite");
  return v;
}

// The option, else the file's room_type or scene_type: a room type itself or a dataset
// type that matches exactly one (roomTypeMatches: "MasterBedroom" -> bedroom).
std::string resolveRoomType(const Fields& f, const UpstreamOptions& opt, const std::string& where) {
  if (!opt.room_type.empty()) return opt.room_type;
  for (const char* key : {"room_type", "scene_type"}) {
    const std::optional<std::string> name = textField(f, key, where);
    if (!name) continue;
    const std::string r = lower(*name);
    if (isRoomType(r)) return r;
    std::vector<std::string> hits;
    for (const auto& t : roomTypes())
      if (roomTypeMatches(*name, t)) hits.push_back(t);
    if (hits.size() == 1) return hits[0];
    throw ConfigError(where + ": " + key + " '" + *name + "' names " +
                      (hits.empty() ? std::string("no room type") : "several room types") +
                      " of bedroom, livingroom, diningroom, library, shelf; give the room type (--room-type)");
  }
  throw ConfigError(where + ": the file names no room type; give it (--room-type)");
}

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// The largest boundary loop of a triangulated floor (x–z), collinear vertices removed;
// empty when the triangles have no closed boundary.
Polygon2 triangleOutline(const std::vector<glm::dvec2>& pts, const std::vector<std::array<std::size_t, 3>>& faces) {
  // Weld vertices that coincide to 0.1 mm (floor meshes repeat them per triangle).
  std::map<std::pair<long long, long long>, int> ids;
  std::vector<glm::dvec2> p;
  std::vector<int> id_of(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto key = std::make_pair(std::llround(pts[i].x * 1e4), std::llround(pts[i].y * 1e4));
    auto it = ids.find(key);
    if (it == ids.end()) {
      it = ids.emplace(key, static_cast<int>(p.size())).first;
      p.push_back(pts[i]);
    }
    id_of[i] = it->second;
  }
  // Directed edges of counter-clockwise triangles; a boundary edge has no reverse.
  std::map<std::pair<int, int>, int> count;
  for (const auto& f : faces) {
    int a = id_of[f[0]], b = id_of[f[1]], c = id_of[f[2]];
    const double area = cross2(p[b] - p[a], p[c] - p[a]);
    if (a == b || b == c || a == c || std::abs(area) < 1e-12) continue;
    if (area < 0) std::swap(b, c);
    ++count[{a, b}];
    ++count[{b, c}];
    ++count[{c, a}];
  }
  std::vector<std::vector<int>> out(p.size());
  for (const auto& [e, n] : count) {
    auto rev = count.find({e.second, e.first});
    for (int k = n - (rev == count.end() ? 0 : rev->second); k > 0; --k) out[e.first].push_back(e.second);
  }
  std::vector<int> best;
  double best_area = 0;
  for (int s = 0; s < static_cast<int>(p.size()); ++s) {
    while (!out[s].empty()) {
      std::vector<int> loop = {s};
      int v = out[s].back();
      out[s].pop_back();
      bool closed = false;
      while (loop.size() <= count.size()) {
        if (v == s) {
          closed = true;
          break;
        }
        if (out[v].empty()) break;
        loop.push_back(v);
        const int w = out[v].back();
        out[v].pop_back();
        v = w;
      }
      if (!closed || loop.size() < 3) continue;
      double area = 0;
      for (std::size_t i = 0; i < loop.size(); ++i) area += cross2(p[loop[i]], p[loop[(i + 1) % loop.size()]]);
      if (std::abs(area) > std::abs(best_area)) {
        best_area = area;
        best = std::move(loop);
      }
    }
  }
  Polygon2 poly;
  const std::size_t n = best.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = p[best[(i + n - 1) % n]], b = p[best[i]], c = p[best[(i + 1) % n]];
    const glm::dvec2 d1 = b - a, d2 = c - b;
    if (std::abs(cross2(d1, d2)) <= 1e-9 * glm::length(d1) * glm::length(d2) && glm::dot(d1, d2) > 0) continue;
    poly.emplace_back(static_cast<float>(b.x), static_cast<float>(b.y));
  }
  return poly;
}

void checkFinite(const Array& a, const std::string& where) {
  if (a.is_text) throw FormatError(where + ": expected numbers, got strings");
  for (std::size_t i = 0; i < a.num.size(); ++i)
    if (!std::isfinite(a.num[i])) throw FormatError(where + ": value " + std::to_string(i) + " is not finite");
}

// The floor of a scene from its keys, else std::nullopt.
std::optional<Polygon2> floorField(const Fields& f, const std::string& where) {
  auto fl = f.find("floor");
  auto fv = f.find("floor_plan_vertices");
  const Array* v = fl != f.end() ? &fl->second : fv != f.end() ? &fv->second : nullptr;
  if (!v) return std::nullopt;
  const std::string key = fl != f.end() ? "floor" : "floor_plan_vertices";
  checkFinite(*v, where + ": " + key);
  if (v->count() == 0) return Polygon2{};
  if (v->rank() != 2 || (v->shape[1] != 2 && !(key == "floor_plan_vertices" && v->shape[1] == 3)))
    throw FormatError(where + ": " + key + ": expected [V,2] (x, z)" +
                      (key == "floor" ? std::string() : " or [V,3] (x, y, z)") + " vertices, got shape " +
                      v->shapeString());
  const std::size_t cols = v->shape[1], zc = cols == 3 ? 2 : 1;
  std::vector<glm::dvec2> pts;
  for (std::size_t i = 0; i < v->shape[0]; ++i) pts.emplace_back(v->num[i * cols], v->num[i * cols + zc]);

  Polygon2 poly;
  auto ff = f.find("floor_plan_faces");
  if (key == "floor_plan_vertices" && ff != f.end()) {
    const Array& fa = ff->second;
    checkFinite(fa, where + ": floor_plan_faces");
    if (fa.count() % 3 != 0 || (fa.rank() != 2 && fa.count() != 0) || (fa.rank() == 2 && fa.shape[1] != 3))
      throw FormatError(where + ": floor_plan_faces: expected [F,3] vertex indices, got shape " + fa.shapeString());
    std::vector<std::array<std::size_t, 3>> faces(fa.count() / 3);
    for (std::size_t i = 0; i < fa.count(); ++i) {
      const double x = fa.num[i];
      if (x < 0 || x >= static_cast<double>(pts.size()) || x != std::floor(x))
        throw FormatError(where + ": floor_plan_faces[" + std::to_string(i / 3) + "][" + std::to_string(i % 3) +
                          "]: expected a vertex index in [0, " + std::to_string(pts.size()) + "), got " + num(x));
      faces[i / 3][i % 3] = static_cast<std::size_t>(x);
    }
    poly = triangleOutline(pts, faces);
    if (poly.size() < 3) throw FormatError(where + ": floor_plan_faces: the floor mesh has no closed outline");
  } else {
    for (const auto& q : pts) poly.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    if (poly.size() >= 2 && poly.front() == poly.back()) poly.pop_back();
  }
  return normalisePolygon(poly);
}

// ---------------------------------------------------------------------------------
// Class names: exact, through the class table's aliases, or (LayoutGPT) the nearest one.

struct Vocabulary {
  std::string room_type;
  ClassTable table;
  std::vector<std::pair<std::string, std::string>> candidates;  // (name, class): classes, then aliases
};

// Lower case, runs of anything but letters and digits -> one '_', no '_' at the ends.
std::string snakeCase(const std::string& s) {
  std::string out;
  bool sep = false;
  for (unsigned char c : s) {
    if (std::isalnum(c)) {
      if (sep && !out.empty()) out += '_';
      sep = false;
      out += static_cast<char>(std::tolower(c));
    } else {
      sep = true;
    }
  }
  return out;
}

std::set<std::string> tokens(const std::string& snake) {
  std::set<std::string> out;
  std::size_t b = 0;
  while (b < snake.size()) {
    std::size_t e = snake.find('_', b);
    if (e == std::string::npos) e = snake.size();
    std::string t = snake.substr(b, e - b);
    if (t.size() > 3 && t.back() == 's') t.pop_back();  // plural: "nightstands" ~ "nightstand"
    if (!t.empty()) out.insert(t);
    b = e + 1;
  }
  return out;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Similarity in [0, 2]: token overlap (Jaccard) + 1 - normalised edit distance.
// Below kMinSimilarity (no shared word and under half the letters alike) a name is no
// near miss of any class: "spaceship" is an error, not a chair.
constexpr double kMinSimilarity = 0.5;
double similarity(const std::string& a, const std::string& b) {
  const auto ta = tokens(a), tb = tokens(b);
  std::size_t common = 0;
  for (const auto& t : ta) common += tb.count(t);
  const std::size_t uni = ta.size() + tb.size() - common;
  const double jaccard = uni ? static_cast<double>(common) / static_cast<double>(uni) : 0.0;
  const std::size_t len = std::max(a.size(), b.size());
  const double edit = len ? 1.0 - static_cast<double>(editDistance(a, b)) / static_cast<double>(len) : 1.0;
  return jaccard + edit;
}

const Vocabulary& vocabulary(std::map<std::string, Vocabulary>& cache, const std::string& room_type) {
  auto it = cache.find(room_type);
  if (it != cache.end()) return it->second;
  Vocabulary v{room_type, ClassTable::load(room_type), {}};
  for (const auto& c : v.table.classes()) v.candidates.emplace_back(snakeCase(c), c);
  // The 3D-FUTURE aliases of the table (ClassTable::load has checked the file).
  const Json j = readJsonFile(configsDir() / "classes" / (room_type + ".json"));
  if (j.contains("categories") && j["categories"].is_object())
    for (auto a = j["categories"].begin(); a != j["categories"].end(); ++a)
      if (a.value().is_string()) v.candidates.emplace_back(snakeCase(a.key()), a.value().get<std::string>());
  return cache.emplace(room_type, std::move(v)).first->second;
}

// The class of `name`: a class itself, its snake_case form, or a 3D-FUTURE alias.
std::optional<std::string> exactClass(const Vocabulary& v, const std::string& name) {
  if (v.table.indexOf(name) >= 0) return name;
  const std::string s = snakeCase(name);
  if (v.table.indexOf(s) >= 0) return s;
  if (auto c = v.table.classOf(name)) return c;
  for (const auto& [cand, cls] : v.candidates)
    if (cand == s) return cls;
  return std::nullopt;
}

std::pair<std::string, double> nearestClass(const Vocabulary& v, const std::string& name) {
  const std::string s = snakeCase(name);
  std::pair<std::string, double> best{v.table.classes().empty() ? std::string() : v.table.classes()[0], -1.0};
  for (const auto& [cand, cls] : v.candidates) {
    const double sim = similarity(s, cand);
    if (sim > best.second) best = {cls, sim};
  }
  return best;
}

// ---------------------------------------------------------------------------------
// Array formats (ATISS / DiffuScene, PhyScene, M3DLayout): one scene from its Fields.

struct Context {
  std::string origin;  // the file
  AnchorFormat fmt;
  const UpstreamOptions* opt;
  std::map<std::string, Vocabulary> vocabularies;
};

const Array& requireArray(const Fields& f, const std::string& key, const std::string& where) {
  auto it = f.find(key);
  if (it == f.end()) throw FormatError(where + ": missing key '" + key + "'");
  return it->second;
}

// Checks that `a` has `n` rows (n = the rows of translations) of one of `widths` values
// ([N] counts as width 1); no widths: any row shape.
void checkRows(const Array& a, const std::string& key, std::size_t n, const std::string& where,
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
  s.floor = floorField(f, where).value_or(ctx.opt->floor);
  if (!s.floor.empty()) s.floor = normalisePolygon(s.floor);
  const Vocabulary& vocab = vocabulary(ctx.vocabularies, s.room_type);
  const auto& classes = vocab.table.classes();

  const Array& t = requireArray(f, "translations", where);
  const std::size_t n = t.count() == 0 ? 0 : t.rows();
  checkRows(t, "translations", n, where, {3});
  const Array& sz = requireArray(f, "sizes", where);
  checkRows(sz, "sizes", n, where, {3});
  const Array& an = requireArray(f, "angles", where);
  checkRows(an, "angles", n, where, {1, 2});
  const bool use_names = ctx.fmt == AnchorFormat::kM3dLayout;
  const Array& cl = requireArray(f, use_names ? "class_names" : "class_labels", where);
  const Array* obj = nullptr;
  if (ctx.fmt == AnchorFormat::kPhyScene) {
    obj = &requireArray(f, "objectness", where);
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
    if (n && cl.rank() == 2 && cl.shape[1] < classes.size())
      throw FormatError(where + ": class_labels has " + std::to_string(cl.shape[1]) + " columns, the " + s.room_type +
                        " vocabulary has " + std::to_string(classes.size()) + " classes");
  }

  for (std::size_t i = 0; i < n; ++i) {
    const std::string slot = "[" + std::to_string(i) + "]";
    if (obj && !(obj->num[i] < 0)) continue;  // PhyScene: an empty slot
    // Class of the slot.
    std::string cls;
    if (use_names) {
      const std::string& name = cl.text[i];
      auto c = exactClass(vocab, name);
      if (!c)
        throw FormatError(where + ": class_names" + slot + ": unknown category '" + name + "' for room type " +
                          s.room_type);
      cls = *c;
    } else if (cl.rank() == 1) {
      const double k = cl.num[i];
      if (!std::isfinite(k) || k < 0 || k >= static_cast<double>(classes.size()) || k != std::floor(k))
        throw FormatError(where + ": class_labels" + slot + ": expected a class index in [0, " +
                          std::to_string(classes.size()) + "), got " + num(k));
      cls = classes[static_cast<std::size_t>(k)];
    } else {
      const std::size_t c = cl.shape[1];
      std::size_t arg = 0;
      for (std::size_t k = 0; k < c; ++k) {
        const double x = cl.num[i * c + k];
        if (!std::isfinite(x))
          throw FormatError(where + ": class_labels" + slot + "[" + std::to_string(k) + "] is not finite");
        if (x > cl.num[i * c + arg]) arg = k;
      }
      if (!(cl.num[i * c + arg] > 0)) throw FormatError(where + ": class_labels" + slot + ": no class set (all zero)");
      if (arg >= classes.size()) {
        spdlog::warn(
            "{}: class_labels{}: argmax at column {}, past the {} classes of {} (a 'start'/'end' column); "
            "slot dropped",
            where, slot, arg, classes.size(), s.room_type);
        continue;
      }
      cls = classes[arg];
    }
    // The box.
    Box b;
    b.category = cls;
    const std::string obj_where = where + " slot " + slot + " (" + cls + ")";
    for (int k = 0; k < 3; ++k) {
      const double p = t.num[i * 3 + k], h = sz.num[i * 3 + k];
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

std::vector<AnchorScene> arrayScenes(Context& ctx, const Fields& f, std::size_t k, const std::string& stem) {
  const std::string where = ctx.origin + ": scene " + std::to_string(k);
  const std::optional<std::string> id = textField(f, "scene_id", where);
  const std::string base = id ? *id : stem + "_" + std::to_string(k);
  const auto parts = splitBatch(f, ctx.origin + ": scene '" + base + "'");
  std::vector<AnchorScene> out;
  const bool batch = f.count("translations") && f.at("translations").rank() == 3;
  for (std::size_t b = 0; b < parts.size(); ++b)
    out.push_back(arrayScene(ctx, parts[b], batch ? base + "_" + std::to_string(b) : base));
  return out;
}

// ---------------------------------------------------------------------------------
// LayoutGPT.

// A number, or a string holding one with a unit ("92px", "90 degrees").
double layoutNumber(const Json& v, const std::string& where) {
  double d = 0;
  if (v.is_number()) {
    d = v.get<double>();
  } else if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    d = std::strtod(s.c_str(), &end);
    std::string rest = lower(std::string(end));
    rest.erase(std::remove_if(rest.begin(), rest.end(), [](unsigned char c) { return std::isspace(c); }), rest.end());
    if (end == s.c_str() || !(rest.empty() || rest == "px" || rest == "deg" || rest == "degree" || rest == "degrees"))
      throw FormatError(where + ": expected a number (optionally with px or degrees), got " + v.dump());
  } else {
    throw FormatError(where + ": expected a number, got " + v.dump());
  }
  if (!std::isfinite(d)) throw FormatError(where + ": value is not finite");
  if (std::abs(d) > 1e7) throw LimitError(where + ": " + v.dump() + " is implausible (more than 1e7 pixels or degrees)");
  return d;
}

AnchorScene layoutGptScene(Context& ctx, const Json& sj, std::size_t k, const std::string& stem) {
  const std::string w0 = ctx.origin + ": scene " + std::to_string(k);
  Fields f;
  for (const char* key : {"scene_id", "room_type", "scene_type", "height", "floor", "floor_plan_vertices",
                          "floor_plan_faces", "px_per_metre", "room_size"})
    if (sj.contains(key) && !sj[key].is_null()) f[key] = arrayFromJson(sj[key], w0 + ": " + key);
  std::optional<std::string> id = textField(f, "scene_id", w0);
  if (!id && sj.contains("query_id") && (sj["query_id"].is_string() || sj["query_id"].is_number_integer()))
    id = sj["query_id"].is_string() ? sj["query_id"].get<std::string>()
                                    : std::to_string(sj["query_id"].get<long long>());
  AnchorScene s;
  s.scene_id = id && !id->empty() ? *id : stem + "_" + std::to_string(k);
  const std::string where = ctx.origin + ": scene '" + s.scene_id + "'";
  s.room_type = resolveRoomType(f, *ctx.opt, where);
  s.height = static_cast<float>(numberField(f, "height", where).value_or(ctx.opt->height));
  // The file's room (its floor, else its room size at the scale) before the user's floor.
  s.floor = floorField(f, where).value_or(Polygon2{});
  const Polygon2& known_floor = s.floor.empty() ? ctx.opt->floor : s.floor;

  // Room size in pixels, if stated.
  std::optional<glm::dvec2> room_px;
  if (auto it = f.find("room_size"); it != f.end()) {
    const Array& a = it->second;
    checkFinite(a, where + ": room_size");
    if (a.count() != 2 || !(a.num[0] > 0) || !(a.num[1] > 0))
      throw FormatError(where + ": room_size: expected [length, width] > 0 in pixels, got shape " + a.shapeString());
    room_px = glm::dvec2(a.num[0], a.num[1]);
  }
  // The scale: the option, the file's key, or the room size against the floor.
  double ppm = ctx.opt->px_per_metre;
  if (!(ppm > 0)) {
    const std::optional<double> in_file = numberField(f, "px_per_metre", where);
    if (in_file && !(*in_file > 0 && *in_file < 1e7))
      throw FormatError(where + ": px_per_metre: must be a positive number of pixels per metre, got " + num(*in_file));
    ppm = in_file.value_or(0.0);
  }
  if (!(ppm > 0) && room_px && !known_floor.empty()) {
    float lo = known_floor[0].x, hi = known_floor[0].x;
    for (const auto& p : known_floor) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    if (hi > lo) ppm = room_px->x / (hi - lo);
  }
  if (!(ppm > 0) || !std::isfinite(ppm))
    throw ConfigError(where +
                      ": LayoutGPT pixels need a scale: give --px-per-metre, or px_per_metre or room_size "
                      "(with a floor) in the file");
  if (s.floor.empty() && room_px) {
    const float hx = static_cast<float>(room_px->x / ppm / 2), hz = static_cast<float>(room_px->y / ppm / 2);
    s.floor = {{-hx, -hz}, {hx, -hz}, {hx, hz}, {-hx, hz}};
  }
  if (s.floor.empty() && !ctx.opt->floor.empty()) s.floor = normalisePolygon(ctx.opt->floor);
  if (s.floor.empty())
    throw ConfigError(where +
                      ": LayoutGPT positions are measured from the floor's min corner, but the scene has "
                      "no floor: give the room (--room-size) or room_size / floor in the file");
  glm::vec2 lo = s.floor[0];
  for (const auto& p : s.floor) lo = glm::min(lo, p);

  const Vocabulary& vocab = vocabulary(ctx.vocabularies, s.room_type);
  const Json& list = requireKey(sj, "object_list", where);
  if (!list.is_array()) throw FormatError(where + ": object_list: expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ow = where + " object_list[" + std::to_string(i) + "]";
    const Json& e = list[i];
    if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_object())
      throw FormatError(ow + ": expected [category, {length, width, height, left, top, depth, orientation}], got " +
                        e.dump());
    const std::string name = e[0].get<std::string>();
    std::string cls;
    if (auto c = exactClass(vocab, name)) {
      cls = *c;
    } else {
      const auto [nearest, score] = nearestClass(vocab, name);
      if (score < kMinSimilarity)
        throw FormatError(ow + ": unknown category '" + name + "' for room type " + s.room_type +
                          " (the nearest class, '" + nearest + "', is too far: similarity " + num(score) + " of 2)");
      spdlog::warn("{}: category '{}' is no {} class; snapped to the nearest, '{}' (similarity {:.2f} of 2)", ow, name,
                   s.room_type, nearest, score);
      cls = nearest;
    }
    const Json& a = e[1];
    auto field = [&](const char* key) {
      return layoutNumber(requireKey(a, key, ow + " (" + name + ")"), ow + " (" + name + ")." + key);
    };
    const double length = field("length"), width = field("width"), height = field("height");
    const double left = field("left"), top = field("top"), depth = field("depth"), orient = field("orientation");
    const std::array<std::pair<const char*, double>, 3> extents = {
        {{"length", length}, {"width", width}, {"height", height}}};
    for (const auto& [key, v] : extents)
      if (!(v > 0)) throw FormatError(ow + " (" + name + ")." + key + ": must be a positive extent, got " + num(v));
    Box b;
    b.category = cls;
    b.size = glm::vec3(static_cast<float>(length / ppm / 2), static_cast<float>(height / ppm / 2),
                       static_cast<float>(width / ppm / 2));
    b.position = glm::vec3(lo.x + static_cast<float>(left / ppm), static_cast<float>(depth / ppm),
                           lo.y + static_cast<float>(top / ppm));
    b.angle = wrapAngle(static_cast<float>(orient * M_PI / 180.0));
    s.objects.push_back(std::move(b));
  }
  validateAnchorScene(s, &vocab.table.classes(), ctx.origin);
  return s;
}

}  // namespace

AnchorFormat parseAnchorFormat(const std::string& name) {
  const std::string n = lower(name);
  if (n == "native") return AnchorFormat::kNative;
  if (n == "atiss" || n == "diffuscene") return AnchorFormat::kAtiss;
  if (n == "physcene") return AnchorFormat::kPhyScene;
  if (n == "layoutgpt") return AnchorFormat::kLayoutGpt;
  if (n == "m3dlayout") return AnchorFormat::kM3dLayout;
  throw ConfigError("--anchor-format: unknown format '" + name +
                    "'; expected one of native, atiss, diffuscene, physcene, layoutgpt, m3dlayout");
}

std::string anchorFormatName(AnchorFormat fmt) {
  switch (fmt) {
    case AnchorFormat::kNative:
      return "native";
    case AnchorFormat::kAtiss:
      return "atiss";
    case AnchorFormat::kPhyScene:
      return "physcene";
    case AnchorFormat::kLayoutGpt:
      return "layoutgpt";
    case AnchorFormat::kM3dLayout:
      return "m3dlayout";
  }
  return "?";
}

std::vector<AnchorScene> readUpstreamAnchors(const fs::path& file, AnchorFormat fmt, const UpstreamOptions& opt) {
  if (fmt == AnchorFormat::kNative) return readAnchors(file);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw IoError(file.string() + ": no such file");
  Context ctx{file.string(), fmt, &opt, {}};
  const std::string stem = file.stem().string();
  std::vector<AnchorScene> out;
  auto append = [&](std::vector<AnchorScene> v) {
    for (auto& s : v) out.push_back(std::move(s));
  };

  if (lower(file.extension().string()) == ".npz") {
    if (fmt == AnchorFormat::kLayoutGpt) throw FormatError(ctx.origin + ": LayoutGPT object lists are JSON, not .npz");
    append(arrayScenes(ctx, readNpz(file), 0, stem));
  } else {
    const Json j = readJsonFile(file);
    try {
      const std::vector<Json> scenes = jsonScenes(j, ctx.origin);
      for (std::size_t k = 0; k < scenes.size(); ++k) {
        if (fmt == AnchorFormat::kLayoutGpt) {
          out.push_back(layoutGptScene(ctx, scenes[k], k, stem));
        } else {
          append(arrayScenes(ctx, fieldsFromJson(scenes[k], ctx.origin + ": scene " + std::to_string(k)), k, stem));
        }
      }
    } catch (const Json::exception& e) {
      throw FormatError(ctx.origin + ": " + e.what());
    }
  }
  // Scene ids name output folders: they must be unique.
  std::set<std::string> ids;
  for (const auto& s : out)
    if (!ids.insert(s.scene_id).second) throw FormatError(ctx.origin + ": scene_id '" + s.scene_id + "' appears twice");
  return out;
}

}  // namespace voxscene
