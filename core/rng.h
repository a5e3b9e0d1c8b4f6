// The explicit seeded random generator. Every random choice in dvr draws from an Rng passed in
// by the caller, so the same seed gives the same scenes, datasets and plans.
#pragma once

#include <cstdint>
#include <random>

namespace dvr::core {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : seed_(seed), engine_(seed) {}

  std::uint64_t seed() const { return seed_; }
  // Uniform real in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  // Uniform integer in [lo, hi] (inclusive).
  long integer(long lo, long hi) { return std::uniform_int_distribution<long>(lo, hi)(engine_); }
  double normal(double mean = 0.0, double stddev = 1.0) { return std::normal_distribution<double>(mean, stddev)(engine_); }
  bool bernoulli(double p) { return std::bernoulli_distribution(p)(engine_); }
  // An independent generator for sub-task `stream` (e.g. scene i of a dataset): reproducible
  // regardless of how many numbers the parent has drawn.
  Rng fork(std::uint64_t stream) const { return Rng(mix(seed_, stream)); }

  std::mt19937_64& engine() { return engine_; }

 private:
  static std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
    // splitmix64 finalizer over the pair: cheap and well-spread.
    std::uint64_t z = a + 0x9E3779B97F4A7C15ull * (b + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t seed_;
  std::mt19937_64 engine_;
};

}  // namespace dvr::core
