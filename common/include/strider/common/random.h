#pragma once
// strider's own seeded random numbers: the same seed gives the same stream on every platform
// and standard library (no std:: distributions). Two streams share one set of draws:
// - Rng: xoshiro256** seeded through splitmix64, for training, noise and shuffles;
// - SplitMix64: a single 64-bit state, for small fixed streams (bvh-edit --corrupt).
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace strider {

// One step of splitmix64 on `state`: advances it and returns the next output.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The draws of a generator whose `next_u64()` gives 64 random bits.
template <class Source>
class Draws {
 public:
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(self().next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // Uniform integer in [0, n) (0 for n = 0).
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : self().next_u64() % n; }

 private:
  Source& self() { return static_cast<Source&>(*this); }
};

class Rng : public Draws<Rng> {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    for (auto& s : s_) s = splitmix64(seed);
  }
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // The whole state, for checkpoints.
  const std::uint64_t* state() const { return s_; }
  void set_state(const std::uint64_t s[4]) {
    for (int i = 0; i < 4; ++i) s_[i] = s[i];
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

class SplitMix64 : public Draws<SplitMix64> {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next_u64() { return splitmix64(state_); }

 private:
  std::uint64_t state_;
};

// Fisher-Yates: `v` in a uniformly random order drawn from `rng`.
template <class T, class Source>
void shuffle(std::vector<T>& v, Draws<Source>& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

}  // namespace strider
