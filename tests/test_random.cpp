// util/random.h: fixed values for voxscene's own functions, and the written-out
// libstdc++ algorithms against the standard library itself where it is libstdc++ (they
// must agree bit for bit, or outputs made before would change).
#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "voxscene/util/random.h"

using namespace voxscene;

TEST_CASE("hashes and seed mixing give their reference values", "[random]") {
  // The 64-bit FNV-1a starts from voxscene's own offset basis, a digit short of the
  // published one (util/random.h says why it is kept), then takes the published steps;
  // the 32-bit one is the published FNV-1a and gives its published values.
  CHECK(fnv1a64("") == 1469598103934665603ull);
  CHECK(fnv1a64("a") == ((1469598103934665603ull ^ 'a') * 1099511628211ull));
  CHECK(fnv1a64("a") == 0x44bd8ad473cd9906ull);
  CHECK(fnv1a32("a", 1) == 0xe40c292cu);
  CHECK(fnv1a32("foobar", 6) == 0xbf9cf968u);
  // splitmix64's first outputs from state 0 (the reference generator's sequence).
  CHECK(splitmix64(0) == 0xe220a8397b1dcdafull);
  CHECK(splitmix64(0x9E3779B97F4A7C15ull) == 0x6e789e6aa1b965f4ull);
  CHECK(mixSeed(1, 2) != mixSeed(2, 1));
}

TEST_CASE("voxscene's own distributions stay in range and are unbiased enough", "[random]") {
  Rng rng(7);
  double sum = 0;
  int heads = 0;
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 20000; ++i) {
    const double u = unitUniform(rng);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    heads += chance(rng, 0.25);
    const int k = uniformIntMod(rng, -2, 2);
    REQUIRE(k >= -2);
    REQUIRE(k <= 2);
    ++counts[k + 2];
    const std::uint64_t b = uniformBelow(rng, 3);
    REQUIRE(b < 3);
  }
  CHECK(sum / 20000 == Approx(0.5).margin(0.01));
  CHECK(heads / 20000.0 == Approx(0.25).margin(0.01));
  for (int c : counts) CHECK(c / 20000.0 == Approx(0.2).margin(0.01));
  CHECK(uniformIntMod(rng, 3, 3) == 3);
}

// Compiled only where the standard library is libstdc++ on a 64-bit target: elsewhere
// there is nothing to compare with.
#if defined(__GLIBCXX__) && defined(__SIZEOF_INT128__) && SIZE_MAX == UINT64_MAX
TEST_CASE("the written-out libstdc++ algorithms equal the standard library's", "[random]") {
  std::string s;
  for (int len = 0; len < 40; ++len) {
    INFO("string length " << len);
    CHECK(libstdcxx::stringHash(s) == std::hash<std::string>{}(s));
    s.push_back(static_cast<char>(len * 37 + 200));
  }
  CHECK(libstdcxx::stringHash("bedroom_0042") == std::hash<std::string>{}("bedroom_0042"));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Rng a(seed), b(seed);
    std::uniform_real_distribution<double> uniform(-2.5, 3.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    libstdcxx::NormalVariate ours;
    for (int i = 0; i < 200; ++i) {
      REQUIRE(uniform(a) == libstdcxx::uniformReal(b, -2.5, 3.0));
      REQUIRE(normal(a) == ours(b));
      const int e = i % 5;
      REQUIRE(std::uniform_int_distribution<int>(-e, e)(a) == libstdcxx::uniformInt(b, -e, e));
      REQUIRE(std::bernoulli_distribution(0.3)(a) == libstdcxx::bernoulli(b, 0.3));
      const std::uint64_t big = (1ull << 40) + 12345ull * i;
      REQUIRE(std::uniform_int_distribution<std::uint64_t>(0, big)(a) == libstdcxx::uniformUpTo(b, big));
    }
    for (int n = 0; n < 70; ++n) {
      std::vector<int> x(n), y(n);
      std::iota(x.begin(), x.end(), 0);
      y = x;
      std::shuffle(x.begin(), x.end(), a);
      libstdcxx::shuffle(y.begin(), y.end(), b);
      REQUIRE(x == y);
    }
    REQUIRE(a() == b());  // the same number of draws
  }
}
#endif
