// Portable random numbers: hashes, seed mixing, distributions and shuffles whose output
// is the same on every platform and standard library.
//
// std::mt19937_64 is specified bit for bit; std::hash and the standard distributions and
// std::shuffle are not (libstdc++, libc++ and MSVC each use their own algorithms). Every
// output of voxscene that must be reproducible from a seed (synthetic scenes, anchor
// noise, training batches, generation seeds, KID subsets) draws through this header.
//
// Two families:
// - voxscene's own (unitUniform, uniformIn, chance, uniformIntMod): simple and fast, used
//   by `synth` and the newer noise profiles.
// - namespace `libstdcxx`: the exact algorithms of GCC's libstdc++ (GCC 11–14, 64-bit),
//   written out. Outputs made earlier with the standard library (the shipped anchors
//   files, the data order and masks the shipped models were trained with, generation
//   seeds) stay byte-identical, and now come out the same under any standard library.
//   tests/test_random.cpp checks them against the standard library where it is libstdc++.
//
// Thread-safety: free functions; an Rng or a NormalVariate is used by one thread at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <random>
#include <string_view>
#include <utility>

namespace voxscene {

using Rng = std::mt19937_64;

// ---- hashing and seed mixing ----

// The splitmix64 output function (a bijection with good avalanche).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
// One splitmix64 step from state x.
constexpr std::uint64_t splitmix64(std::uint64_t x) { return mix64(x + 0x9E3779B97F4A7C15ull); }
// A seed from two values (e.g. a base seed and an index or a name's hash).
constexpr std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b) {
  return mix64(a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull);
}

// FNV-1a over bytes, 64 and 32 bits. The 64-bit one starts from 1469598103934665603,
// a digit short of the published offset basis (14695981039346656037): kept, since asset
// index keys and synthetic scenes' seeds were made with it.
std::uint64_t fnv1a64(std::string_view bytes);
std::uint32_t fnv1a32(const void* data, std::size_t n);

// ---- voxscene's own distributions ----

// Uniform in [0, 1) from the top 53 bits.
inline double unitUniform(Rng& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }
inline double uniformIn(Rng& rng, double lo, double hi) { return lo + (hi - lo) * unitUniform(rng); }
inline bool chance(Rng& rng, double p) { return unitUniform(rng) < p; }
// Integer in [lo, hi] by modulo (a bias below 2^-40 for the small ranges used); lo when hi <= lo.
inline int uniformIntMod(Rng& rng, int lo, int hi) {
  if (hi <= lo) return lo;
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}
// Integer in [0, n), n > 0, unbiased (rejection of the top partial range).
std::uint64_t uniformBelow(Rng& rng, std::uint64_t n);

// ---- libstdc++'s algorithms, written out ----

namespace libstdcxx {

// std::hash<std::string> (_Hash_bytes with seed 0xc70f6907, 64-bit size_t).
std::uint64_t stringHash(std::string_view s);

// std::generate_canonical<double, 53>: one draw over 2^64, at most nextafter(1, 0).
double canonical(Rng& rng);
// std::uniform_real_distribution<double>(a, b).
inline double uniformReal(Rng& rng, double a, double b) { return canonical(rng) * (b - a) + a; }
// std::bernoulli_distribution(p).
inline bool bernoulli(Rng& rng, double p) { return canonical(rng) < p; }
// std::uniform_int_distribution<unsigned long>(0, range) (Lemire's method over 128 bits).
std::uint64_t uniformUpTo(Rng& rng, std::uint64_t range);
// std::uniform_int_distribution<int>(a, b), a <= b.
inline int uniformInt(Rng& rng, int a, int b) {
  return static_cast<int>(static_cast<std::int64_t>(a) +
                          static_cast<std::int64_t>(uniformUpTo(rng, static_cast<std::uint64_t>(
                                                                         static_cast<std::int64_t>(b) - a))));
}

// std::normal_distribution<double>(0, 1): Marsaglia's polar method; the second value of
// each pair is kept for the next call, as the standard one does.
class NormalVariate {
 public:
  double operator()(Rng& rng);

 private:
  double saved_ = 0;
  bool has_saved_ = false;
};

// std::shuffle with a 64-bit engine: two swap positions from one draw while the range
// allows it, then one draw per position.
template <class RandomIt>
void shuffle(RandomIt first, RandomIt last, Rng& rng) {
  if (first == last) return;
  const std::uint64_t n = static_cast<std::uint64_t>(last - first);
  const std::uint64_t engine_range = ~0ull;  // Rng::max() - Rng::min()
  if (engine_range / n >= n) {
    RandomIt i = first + 1;
    if (n % 2 == 0) std::iter_swap(i++, first + static_cast<std::ptrdiff_t>(uniformUpTo(rng, 1)));
    while (i != last) {
      const std::uint64_t b0 = static_cast<std::uint64_t>(i - first) + 1, b1 = b0 + 1;
      const std::uint64_t x = uniformUpTo(rng, b0 * b1 - 1);
      std::iter_swap(i++, first + static_cast<std::ptrdiff_t>(x / b1));
      std::iter_swap(i++, first + static_cast<std::ptrdiff_t>(x % b1));
    }
    return;
  }
  for (RandomIt i = first + 1; i != last; ++i)
    std::iter_swap(i, first + static_cast<std::ptrdiff_t>(uniformUpTo(rng, static_cast<std::uint64_t>(i - first))));
}

}  // namespace libstdcxx

}  // namespace voxscene
