// Seeded random numbers. Every random draw in the simulator and the campaigns comes from an Rng
// made from the scenario seed, so the same seed gives the same run. Independent streams
// (per UAV, per sensor) are forked by name, so adding a draw in one place does not shift
// the numbers everywhere else.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace interceptor {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : seed_(seed), engine_(Mix(seed)) {}

  // An independent stream derived from this one's seed and a name (FNV-1a of the name).
  Rng Fork(std::string_view name) const;

  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  double Normal(double mean, double stddev) { return std::normal_distribution<double>(mean, stddev)(engine_); }
  bool Bernoulli(double p) { return std::bernoulli_distribution(p)(engine_); }
  int UniformInt(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }

  std::uint64_t seed() const { return seed_; }
  std::mt19937_64& engine() { return engine_; }

 private:
  // SplitMix64 finaliser: nearby seeds give unrelated streams.
  static std::uint64_t Mix(std::uint64_t x);

  std::uint64_t seed_;
  std::mt19937_64 engine_;
};

}  // namespace interceptor
