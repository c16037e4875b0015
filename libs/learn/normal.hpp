#pragma once
// Standard normal draws from eco::Rng, written out (Box-Muller) because std::normal_distribution
// differs between standard libraries and training must replay bit for bit from a seed.
#include "common/rng.hpp"

namespace eco::learn {

class NormalSampler {
 public:
  explicit NormalSampler(std::uint64_t seed) : rng_(seed) {}
  double next();

 private:
  Rng rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace eco::learn
