#pragma once
// Deterministic random streams keyed by (seed, component name, index) (DESIGN.md boundary 4).
// Never a global or clock-seeded generator; the normal sampler is our own so results do not
// depend on the standard library's distribution implementations.
#include <cstdint>
#include <string_view>

namespace lagr::core {

/// 64-bit FNV-1a hash of a component name.
uint64_t HashName(std::string_view name);

/// xoshiro256** generator seeded through SplitMix64 from (seed, HashName(component), index).
class Rng {
 public:
  Rng(uint64_t seed, std::string_view component, uint64_t index = 0);
  /// Next raw 64-bit value.
  uint64_t Next() {
    // Inline: the signal models draw one or two values per sample.
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n); n > 0.
  uint64_t Below(uint64_t n);
  /// Standard normal (Marsaglia polar method, our own implementation).
  double Normal();
  /// Normal with mean and standard deviation.
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  /// Poisson-distributed count with the given mean (>= 0).
  uint64_t Poisson(double mean);

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace lagr::core
