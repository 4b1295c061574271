// A valid two-object bedroom as .npz members (one .npy each), and a zip writer: the
// scene fuzz_npy mutates one member of, and the .npz seeds of make_seeds.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <zip.h>

#include "voxscene/io/class_table.h"

namespace voxscene::fuzz {

using NpzMembers = std::vector<std::pair<std::string, std::string>>;  // (key, .npy bytes)

// A version 1.0 .npy: magic, header dict padded to 64 bytes, raw little-endian data.
inline std::string npyBytes(const std::string& descr, const std::vector<std::size_t>& shape, const void* data,
                            std::size_t nbytes) {
  std::string sh = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) sh += (i ? ", " : "") + std::to_string(shape[i]);
  sh += shape.size() == 1 ? ",)" : ")";
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + sh + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\0';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  out += header;
  out.append(static_cast<const char*>(data), nbytes);
  return out;
}

template <typename T>
std::string npy(const std::string& descr, const std::vector<std::size_t>& shape, const std::vector<T>& v) {
  return npyBytes(descr, shape, v.data(), v.size() * sizeof(T));
}

// A 0-d '<U' string, or a [n] array of strings of equal width.
inline std::string npyStrings(const std::vector<std::string>& s, bool scalar) {
  std::size_t width = 1;
  for (const auto& x : s) width = std::max(width, x.size());
  std::vector<std::uint32_t> cps;
  for (const auto& x : s)
    for (std::size_t k = 0; k < width; ++k) cps.push_back(k < x.size() ? static_cast<unsigned char>(x[k]) : 0);
  return npyBytes("<U" + std::to_string(width), scalar ? std::vector<std::size_t>{} : std::vector<std::size_t>{s.size()},
                  cps.data(), cps.size() * 4);
}

// Every key any array format reads, for a double bed and a nightstand on a 4 x 4 m
// floor given as the ATISS triangle mesh (two triangles). PhyScene's objectness marks
// both slots as objects; m3dlayout reads class_names, the others class_labels.
inline NpzMembers validBedroomMembers() {
  const ClassTable table = ClassTable::load("bedroom");
  const std::size_t c = table.classes().size() + 2;  // + DiffuScene's start / end columns
  std::vector<float> labels(2 * c, 0.f);
  labels[0 * c + static_cast<std::size_t>(table.indexOf("double_bed"))] = 1.f;
  labels[1 * c + static_cast<std::size_t>(table.indexOf("nightstand"))] = 1.f;
  const std::vector<float> verts = {-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, -2, 2, 0, 2, -2, 0, 2};
  return {
      {"class_labels", npy("<f4", {2, c}, labels)},
      {"class_names", npyStrings({"double_bed", "nightstand"}, false)},
      {"translations", npy("<f8", {2, 3}, std::vector<double>{0.5, 0.3, -0.2, 1.5, 0.25, 1.2})},
      {"sizes", npy("<f4", {2, 3}, std::vector<float>{0.8f, 0.3f, 1.0f, 0.2f, 0.25f, 0.2f})},
      {"angles", npy("<f4", {2, 1}, std::vector<float>{1.57f, 0.f})},
      {"objectness", npy("<f4", {2}, std::vector<float>{-1.f, -1.f})},
      {"scene_id", npyStrings({"Bedroom-1"}, true)},
      {"scene_type", npyStrings({"MasterBedroom"}, true)},
      {"height", npy("<f8", {}, std::vector<double>{2.6})},
      {"floor_plan_vertices", npy("<f4", {6, 3}, verts)},
      {"floor_plan_faces", npy("<i8", {2, 3}, std::vector<std::int64_t>{0, 1, 2, 3, 4, 5})},
  };
}

// Writes `members` as "<key>.npy" entries, stored uncompressed. Aborts on failure (a
// broken harness, not a finding).
inline void writeNpz(const std::filesystem::path& path, const NpzMembers& members) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  bool ok = z != nullptr;
  for (std::size_t i = 0; ok && i < members.size(); ++i) {
    // libzip reads the bytes at zip_close; `members` outlives it, so no copy is needed.
    const std::string& bytes = members[i].second;
    zip_source_t* src = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    const zip_int64_t idx = src ? zip_file_add(z, (members[i].first + ".npy").c_str(), src, ZIP_FL_OVERWRITE) : -1;
    ok = idx >= 0 && zip_set_file_compression(z, static_cast<zip_uint64_t>(idx), ZIP_CM_STORE, 0) == 0;
  }
  if (!ok || zip_close(z) != 0) {
    std::fprintf(stderr, "voxscene fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

}  // namespace voxscene::fuzz
