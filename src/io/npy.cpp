#include "voxscene/io/npy.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "voxscene/error.h"
#include "voxscene/util/limits.h"
#include "voxscene/util/utf8.h"

namespace voxscene {

namespace {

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

}  // namespace

std::string NdArray::shapeString() const {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

NdArray NdArray::slice(std::size_t b) const {
  NdArray a;
  a.is_text = is_text;
  a.shape.assign(shape.begin() + 1, shape.end());
  const std::size_t n = rowSize();
  if (is_text)
    a.text.assign(text.begin() + b * n, text.begin() + (b + 1) * n);
  else
    a.num.assign(num.begin() + b * n, num.begin() + (b + 1) * n);
  return a;
}

NdArray parseNpy(const std::string& bytes, const std::string& where) {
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

  return decodeNumpyData(h.descr, h.shape, b + data_start, bytes.size() - data_start, where);
}

NdArray decodeNumpyData(const std::string& descr, const std::vector<std::size_t>& shape, const unsigned char* data,
                        std::size_t size, const std::string& where) {
  // dtype: byte order, kind, item size.
  const std::string& d = descr;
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

  NdArray a;
  a.shape = shape;
  // The element count, checked against the items the data holds as it is multiplied:
  // dimensions of up to 2^40 each overflow a plain product (to 0, passing the check).
  const std::size_t item_bytes = kind == 'U' ? 4 * item : item;
  const std::size_t capacity = size / item_bytes;
  const bool has_zero = std::find(shape.begin(), shape.end(), std::size_t(0)) != shape.end();
  std::size_t n = has_zero ? 0 : 1;
  for (std::size_t s : shape)
    if (!has_zero) n = n > capacity / s ? capacity + 1 : n * s;  // capacity + 1: more than the data holds
  if (n > capacity)
    throw FormatError(where + ": the data is shorter than its shape " + a.shapeString() + " of " + d);
  checkMemoryBudget(static_cast<double>(n) * (kind == 'U' ? 32.0 + item : sizeof(double)),
                    where + ": an array of shape " + a.shapeString());
  const unsigned char* p = data;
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

}  // namespace voxscene
