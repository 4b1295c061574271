// Read-only zip archives: the .npz files upstream planners write (a zip of .npy entries,
// docs/formats.md §4) and Sweet Home 3D's .sh3f furniture catalogs. libzip stays behind
// a pimpl. Every read is checked before and after: the size the directory claims against
// what the archive can hold (a damaged directory claims gigabytes from a few bytes), the
// compression method (stored or deflated, what numpy and Java write), and the entry's
// CRC-32 (libzip checks it only once a read reaches the end).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace voxscene {

class ZipArchive {
 public:
  // Throws FormatError naming the file when its content is no zip archive, IoError when
  // it cannot be opened at all (missing, unreadable).
  explicit ZipArchive(const std::filesystem::path& path);
  ~ZipArchive();
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  const std::filesystem::path& path() const;
  bool contains(const std::string& entry) const;
  // Entries, in directory order: their count and names ("" for an entry without one).
  std::size_t size() const;
  std::string name(std::size_t index) const;
  // The whole content of an entry. Throws FormatError naming "<archive>:<entry>" when it
  // is missing, claims more than the archive holds, uses another compression method,
  // reads short or fails its CRC-32.
  std::string read(const std::string& entry) const;
  std::string read(std::size_t index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxscene
