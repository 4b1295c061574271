// The bytes of a .npy file (magic, version, header dict padded to 64 bytes, raw data):
// fixtures for the .npz reader of the upstream anchor formats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace testnpy {

inline std::string npyBytes(const std::string& descr, const std::vector<std::size_t>& shape, const void* data,
                            std::size_t nbytes, int major = 1, bool fortran = false) {
  std::string sh = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) sh += (i ? ", " : "") + std::to_string(shape[i]);
  sh += shape.size() == 1 ? ",)" : ")";
  std::string header =
      "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': " + sh + ", }";
  const std::size_t prefix = major == 1 ? 10 : 12;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  const std::uint32_t len = static_cast<std::uint32_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>((len >> 8) & 0xff);
  if (major != 1) {
    out += static_cast<char>((len >> 16) & 0xff);
    out += static_cast<char>((len >> 24) & 0xff);
  }
  out += header;
  out.append(static_cast<const char*>(data), nbytes);
  return out;
}

template <typename T>
std::string npy(const std::string& descr, const std::vector<std::size_t>& shape, const std::vector<T>& v, int major = 1,
                bool fortran = false) {
  return npyBytes(descr, shape, v.data(), v.size() * sizeof(T), major, fortran);
}

}  // namespace testnpy
