#pragma once
/// Deterministic random numbers, independent of thread count and of the standard library's
/// distribution implementations.
///
/// Every stochastic quantity draws from a `Rng` seeded by `StreamSeed(seed, stream...)`, a
/// SplitMix64 hash of the user's seed and the stream's indices (attempt number, parameter
/// index, device index). A parallel loop that seeds each iteration from its own indices thus
/// gives bitwise-identical results whatever the number of threads or the schedule.

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace shoal {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
constexpr uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Seed for one independent stream, derived from the user seed and the stream's indices.
inline uint64_t StreamSeed(uint64_t seed, std::initializer_list<uint64_t> stream) {
  uint64_t h = SplitMix64(seed);
  for (uint64_t s : stream) h = SplitMix64(h ^ SplitMix64(s + 0x632BE59BD9B4E019ull));
  return h;
}

/// xoshiro256** (Blackman & Vigna 2018), seeded through SplitMix64. Small, fast, portable.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t x = seed;
    for (auto& s : s_) {
      x += 0x9E3779B97F4A7C15ull;
      s = SplitMix64(x);
    }
  }
  /// Next 64 random bits.
  uint64_t NextU64() {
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
  /// Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal (Box-Muller; uses two uniforms per call, no cached state).
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace shoal
