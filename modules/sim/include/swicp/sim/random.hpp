#pragma once
// Deterministic randomness for the simulator. Every stream is seeded from (scenario seed, purpose, index)
// through hashing, so output never depends on iteration order of unordered containers, thread timing or
// the standard library's distribution implementations (std::*_distribution differ between vendors).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace swicp::sim {

/// SplitMix64 finaliser: a cheap, well-mixed 64-bit hash.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

constexpr std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }
constexpr std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return hashCombine(hashCombine(a, b), c);
}

/// Uniform [0,1) from the top 53 bits of a hash.
constexpr double unitFromHash(std::uint64_t h) { return static_cast<double>(h >> 11U) * 0x1.0p-53; }

/// Hash of an integer lattice point, for value noise and world-fixed patterns.
constexpr std::uint64_t latticeHash(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  return hashCombine(seed, static_cast<std::uint64_t>(ix), static_cast<std::uint64_t>(iy));
}

/// xoshiro256** generator with explicit, portable distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t s = seed;
    for (auto& word : state_) word = mix64(s++);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5U, 7) * 9U;
    const std::uint64_t t = state_[1] << 17U;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  double uniform() { return unitFromHash(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  /// Integer in [0, n).
  int index(int n) { return static_cast<int>(uniform() * n) % (n > 0 ? n : 1); }
  /// Box-Muller, both values used (the second is cached for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0,1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  double exponential(double mean) { return -mean * std::log(1.0 - uniform()); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Smooth value noise in [-1, 1] with unit wavelength (cubic-smoothstep interpolation of lattice values).
inline double valueNoise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx;
  const double ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx);
  const double sy = ty * ty * (3.0 - 2.0 * ty);
  auto v = [&](std::int64_t i, std::int64_t j) { return 2.0 * unitFromHash(latticeHash(i, j, seed)) - 1.0; };
  const double a = v(ix, iy) + sx * (v(ix + 1, iy) - v(ix, iy));
  const double b = v(ix, iy + 1) + sx * (v(ix + 1, iy + 1) - v(ix, iy + 1));
  return a + sy * (b - a);
}

/// Sum of `octaves` value-noise layers, each half the wavelength and amplitude of the previous one.
inline double fractalNoise(double x, double y, double wavelength, int octaves, std::uint64_t seed) {
  double sum = 0.0;
  double amplitude = 1.0;
  double frequency = 1.0 / wavelength;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * valueNoise(x * frequency, y * frequency, hashCombine(seed, static_cast<std::uint64_t>(o)));
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum;
}

}  // namespace swicp::sim
