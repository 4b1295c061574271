// SHA-256 (OpenSSL's libcrypto) for the integrity checks of what we load back: model
// packages list the digest of each file in model.json, checkpoints carry the digest of
// their weights, asset indexes and block shards the digest of their payload. A flipped
// byte is then an error naming the file, never a model that silently samples nothing.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace voxscene {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t bytes);
  void update(const std::string& s) { update(s.data(), s.size()); }
  // The digest as 64 lowercase hex digits; the object cannot be updated afterwards.
  std::string hex();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string sha256Hex(const std::string& bytes);
// Streams the file; throws IoError naming it when it cannot be read.
std::string sha256File(const std::filesystem::path& path);

}  // namespace voxscene
