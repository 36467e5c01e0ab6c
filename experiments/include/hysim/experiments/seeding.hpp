#pragma once
// Seeds and random streams that give the same numbers on every run, thread count and rank.
// std::normal_distribution is implementation-defined, so normal variates come from Box-Muller on
// std::mt19937_64 (which the standard fixes bit for bit).
//
//   std::uint64_t s = point_seed(sweep_seed, 7);          // point 7's seed, whoever computes it
//   GaussianStream noise(stream_seed(s, "encoder upper"));
//   double e = 1e-3 * noise.next();                       // N(0, 1e-6)
#include <cstdint>
#include <random>
#include <string_view>

namespace hysim::experiments {

/// SplitMix64's finaliser: a bijection of 64-bit words that scatters nearby inputs.
std::uint64_t splitmix64(std::uint64_t x);
/// The seed of sweep point `index` in a sweep seeded with `sweep_seed`.
std::uint64_t point_seed(std::uint64_t sweep_seed, std::size_t index);
/// A seed for the stream called `name` (a channel, a parameter) under `seed`: adding or removing
/// other streams does not change this one.
std::uint64_t stream_seed(std::uint64_t seed, std::string_view name);

/// Standard normal variates, N(0, 1).
class GaussianStream {
 public:
  /// Seeds the std::mt19937_64 engine with `seed`: the same seed gives the same sequence everywhere.
  explicit GaussianStream(std::uint64_t seed) : engine_(seed) {}
  /// The next N(0, 1) variate (Box-Muller: each pair of uniforms gives two, returned one per call).
  double next();
  /// Uniform on [0, 1), 53 random bits.
  double uniform();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hysim::experiments
