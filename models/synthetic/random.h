// The seeded random numbers of the synthetic corpus: SplitMix64 and an approximately normal draw.
//
// Written out here rather than taken from <random> because the standard distributions are not
// specified bit for bit: the same seed must give the same corpus with every standard library.
#pragma once

#include <cstdint>

namespace exvis::synthetic {

// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit state, one multiply-xorshift chain a draw.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  // Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Zero mean, unit variance, bell-shaped (Irwin-Hall: the sum of four 16-bit uniforms, so
  // |value| <= 2 sqrt(3)): one 64-bit draw a sample, cheap enough for per-vertex noise.
  double normal() { return (static_cast<double>(uniform_sum()) - kSumMean) * kSumInvStd; }
  float normal_float() {
    return (static_cast<float>(uniform_sum()) - static_cast<float>(kSumMean)) *
           static_cast<float>(kSumInvStd);
  }

 private:
  // Each 16-bit uniform has mean 32767.5 and variance (65536^2 - 1) / 12.
  static constexpr double kSumMean = 4.0 * 32767.5;
  static constexpr double kSumInvStd = 1.0 / 37837.227237206;  // 1 / sqrt(4 (65536^2 - 1) / 12)

  uint32_t uniform_sum() {
    const uint64_t bits = next();
    return static_cast<uint32_t>((bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) +
                                 ((bits >> 32) & 0xFFFF) + (bits >> 48));
  }

  uint64_t state_;
};

// A seed for one purpose of one item, decorrelated from the parent seed and from its siblings.
inline uint64_t derive_seed(uint64_t seed, uint64_t stream, uint64_t index = 0) {
  Random mix(seed ^ (stream * 0xD1B54A32D192ED03ull) ^ (index * 0x8CB92BA72F3D8DD7ull));
  mix.next();
  return mix.next();
}

}  // namespace exvis::synthetic
