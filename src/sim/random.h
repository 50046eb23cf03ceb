// Seeded randomness for the simulator. Every generator is owned by the object that uses it and is
// derived from the user's seed and a purpose key, so that adding a take or changing --fps never
// changes the people or gestures of another take.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>

namespace pointing::sim {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A seed derived from a base seed and a path of keys (subject index, take index, purpose).
inline std::uint64_t DeriveSeed(std::uint64_t seed, std::initializer_list<std::uint64_t> keys) {
  std::uint64_t h = Mix64(seed);
  for (std::uint64_t k : keys) h = Mix64(h ^ Mix64(k + 0x632be59bd9b4e019ULL));
  return h;
}

/// A small wrapper over std::mt19937_64 with the draws the simulator needs.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(engine_);
  }
  double Normal(double mean, double sigma) {
    return mean + sigma * std::normal_distribution<double>(0.0, 1.0)(engine_);
  }
  /// Uniform integer in [lo, hi].
  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  bool Bernoulli(double p) { return Uniform(0.0, 1.0) < p; }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pointing::sim
