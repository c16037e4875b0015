#include "learn/normal.hpp"

#include <cmath>
#include <numbers>

namespace eco::learn {

double NormalSampler::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 1 - u lies in (0, 1], so the logarithm is finite.
  const double radius = std::sqrt(-2.0 * std::log(1.0 - rng_.uniform01()));
  const double angle = 2.0 * std::numbers::pi * rng_.uniform01();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace eco::learn
