#pragma once
// Seeded randomness that is identical on every platform: std::mt19937_64's output sequence is
// fixed by the standard, but the std distributions are not, so the mappings to uniform,
// exponential and index draws are written here.
#include <cstdint>
#include <random>
#include <string_view>

namespace eco {

// Mixes a parent seed with a label and an index into an independent child seed (splitmix64 over
// FNV-1a), so that streams for different approaches or purposes never overlap.
std::uint64_t derive_seed(std::uint64_t parent, std::string_view label, std::uint64_t index = 0);

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [lo, hi], both ends included.
  long uniform_int(long lo, long hi);
  // Exponentially distributed with the given rate (events per unit), for Poisson arrivals.
  double exponential(double rate);
  bool bernoulli(double p) { return uniform01() < p; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace eco
