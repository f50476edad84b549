#pragma once
// strider's own seeded random numbers (xoshiro256** seeded through splitmix64): the same seed
// gives the same stream on every platform and standard library.
#include <cstdint>

namespace strider::nn {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);
  std::uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller).
  double normal();
  // Uniform integer in [0, n).
  std::uint64_t below(std::uint64_t n);
  // The whole state, for checkpoints.
  const std::uint64_t* state() const { return s_; }
  void set_state(const std::uint64_t s[4]);

 private:
  std::uint64_t s_[4];
};

}  // namespace strider::nn
