#include "voxscene/util/random.h"

#include <cmath>
#include <limits>

namespace voxscene {

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::uint32_t fnv1a32(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 16777619u;
  }
  return h;
}

std::uint64_t uniformBelow(Rng& rng, std::uint64_t n) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = kMax - kMax % n;
  std::uint64_t r;
  do r = rng();
  while (r >= limit);
  return r % n;
}

namespace libstdcxx {

namespace {

constexpr std::uint64_t kHashMul = (0xc6a4a793ull << 32) + 0x5bd1e995ull;
constexpr std::uint64_t shiftMix(std::uint64_t v) { return v ^ (v >> 47); }

// n (< 8 for the tail, 8 for a word) bytes as a little-endian integer, as x86 loads them.
std::uint64_t loadLittleEndian(const unsigned char* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;) v = (v << 8) + p[i];
  return v;
}

}  // namespace

std::uint64_t stringHash(std::string_view s) {
  const auto* buf = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t len = s.size();
  const std::size_t aligned = len & ~std::size_t{7};
  std::uint64_t hash = 0xc70f6907ull ^ (static_cast<std::uint64_t>(len) * kHashMul);
  for (std::size_t i = 0; i < aligned; i += 8) {
    const std::uint64_t data = shiftMix(loadLittleEndian(buf + i, 8) * kHashMul) * kHashMul;
    hash ^= data;
    hash *= kHashMul;
  }
  if ((len & 7) != 0) {
    hash ^= loadLittleEndian(buf + aligned, len & 7);
    hash *= kHashMul;
  }
  hash = shiftMix(hash) * kHashMul;
  return shiftMix(hash);
}

double canonical(Rng& rng) {
  const double r = static_cast<double>(rng()) / 18446744073709551616.0;  // / 2^64
  return r >= 1.0 ? std::nextafter(1.0, 0.0) : r;
}

std::uint64_t uniformUpTo(Rng& rng, std::uint64_t range) {
  if (range == ~0ull) return rng();
  const std::uint64_t n = range + 1;
  unsigned __int128 product = static_cast<unsigned __int128>(rng()) * n;
  std::uint64_t low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<unsigned __int128>(rng()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

double NormalVariate::operator()(Rng& rng) {
  if (has_saved_) {
    has_saved_ = false;
    return saved_;
  }
  double x, y, r2;
  do {
    x = 2.0 * canonical(rng) - 1.0;
    y = 2.0 * canonical(rng) - 1.0;
    r2 = x * x + y * y;
  } while (r2 > 1.0 || r2 == 0.0);
  const double mult = std::sqrt(-2 * std::log(r2) / r2);
  saved_ = x * mult;
  has_saved_ = true;
  return y * mult;
}

}  // namespace libstdcxx

}  // namespace voxscene
