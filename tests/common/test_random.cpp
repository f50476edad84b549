// common/random.h: the streams are the published algorithms' (so a seed means the same draws on
// every platform and standard library), and the draws stay in their ranges.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "strider/common/random.h"

using namespace strider;

TEST_CASE("splitmix64 and xoshiro256** give the reference streams", "[random]") {
  // splitmix64 from state 0: the values of Vigna's reference implementation.
  std::uint64_t state = 0;
  CHECK(splitmix64(state) == 0xe220a8397b1dcdafULL);
  CHECK(splitmix64(state) == 0x6e789e6aa1b965f4ULL);
  CHECK(splitmix64(state) == 0x06c45d188009454fULL);
  SplitMix64 small(0);
  CHECK(small.next_u64() == 0xe220a8397b1dcdafULL);
  // xoshiro256** seeded with seed 1 through splitmix64 (an independent implementation's values).
  Rng rng(1);
  CHECK(rng.next_u64() == 0xb3f2af6d0fc710c5ULL);
  CHECK(rng.next_u64() == 0x853b559647364ceaULL);
  CHECK(rng.next_u64() == 0x92f89756082a4514ULL);
  // uniform() is the top 53 bits over 2^53.
  Rng other(42);
  CHECK(other.uniform() == 0.08386297105988216);
}

TEST_CASE("a generator's state saved and restored continues the same stream", "[random]") {
  Rng a(7);
  for (int i = 0; i < 5; ++i) a.next_u64();
  Rng b(123);
  b.set_state(a.state());
  for (int i = 0; i < 10; ++i) CHECK(a.next_u64() == b.next_u64());
  a.reseed(9);
  b.reseed(9);
  CHECK(a.next_u64() == b.next_u64());
  CHECK(Rng(9).next_u64() != Rng(10).next_u64());
}

TEST_CASE("draws stay in their ranges, and a shuffle is a permutation", "[random]") {
  Rng rng(3);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform();
    REQUIRE(u >= 0);
    REQUIRE(u < 1);
    const double v = rng.uniform(-2, 5);
    REQUIRE(v >= -2);
    REQUIRE(v < 5);
    REQUIRE(rng.below(7) < 7);
  }
  CHECK(rng.below(0) == 0);
  // The normal draws have about mean 0 and variance 1 (10^5 draws: within 5 standard errors).
  double sum = 0, square = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    square += x * x;
  }
  CHECK(std::abs(sum / n) < 5 / std::sqrt(double(n)));
  CHECK(square / n == Approx(1).margin(5 * std::sqrt(2.0 / n)));
  std::vector<int> v(50);
  std::iota(v.begin(), v.end(), 0);
  auto shuffled = v;
  shuffle(shuffled, rng);
  CHECK(shuffled != v);
  std::sort(shuffled.begin(), shuffled.end());
  CHECK(shuffled == v);
}
