#include "voxscene/util/checksum.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include "voxscene/error.h"

namespace voxscene {

struct Sha256::Impl {
  EVP_MD_CTX* ctx = nullptr;
  bool done = false;
};

Sha256::Sha256() : impl_(std::make_unique<Impl>()) {
  impl_->ctx = EVP_MD_CTX_new();
  VOX_CHECK(impl_->ctx && EVP_DigestInit_ex(impl_->ctx, EVP_sha256(), nullptr) == 1);
}

Sha256::~Sha256() { EVP_MD_CTX_free(impl_->ctx); }

void Sha256::update(const void* data, std::size_t bytes) {
  VOX_CHECK(!impl_->done);
  if (bytes) VOX_CHECK(EVP_DigestUpdate(impl_->ctx, data, bytes) == 1);
}

std::string Sha256::hex() {
  VOX_CHECK(!impl_->done);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  VOX_CHECK(EVP_DigestFinal_ex(impl_->ctx, md, &n) == 1);
  impl_->done = true;
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out += digits[md[i] >> 4];
    out += digits[md[i] & 15];
  }
  return out;
}

std::string sha256Hex(const std::string& bytes) {
  Sha256 h;
  h.update(bytes);
  return h.hex();
}

std::string sha256File(const std::filesystem::path& path) {
  errno = 0;
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot read " + path.string() + ": " + std::strerror(errno ? errno : ENOENT));
  Sha256 h;
  std::vector<char> buf(1 << 16);
  while (f) {
    f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h.update(buf.data(), static_cast<std::size_t>(f.gcount()));
  }
  if (f.bad()) throw IoError("read failed: " + path.string());
  return h.hex();
}

}  // namespace voxscene
