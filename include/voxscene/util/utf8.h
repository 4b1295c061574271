// UTF-8 encoding of Unicode code points: the readers that decode text stored another way
// (numpy's UTF-32 strings, Java .properties' ISO-8859-1 and \uXXXX escapes) build
// std::strings with it.
#pragma once

#include <cstdint>
#include <string>

namespace voxscene {

// Appends code point `c` (at most 0x10FFFF) as one to four UTF-8 bytes.
inline void appendUtf8(std::string& s, std::uint32_t c) {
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

}  // namespace voxscene
