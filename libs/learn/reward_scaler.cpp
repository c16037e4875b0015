#include "learn/reward_scaler.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace eco::learn {

RewardScaler::RewardScaler(double gamma, double epsilon) : gamma_(gamma), epsilon_(epsilon) {
  if (!(gamma >= 0 && gamma <= 1) || !(epsilon > 0)) {
    throw std::invalid_argument("reward scaler: gamma in [0, 1] and epsilon > 0 needed");
  }
}

void RewardScaler::scale(RolloutBatch& batch) {
  std::size_t step = 0;
  for (const Segment& segment : batch.segments) {
    double ret = 0.0;
    for (std::size_t k = 0; k < segment.step_count; ++k, ++step) {
      const double discount = k == 0 ? 0.0 : std::pow(gamma_, batch.durations[step - 1]);
      ret = discount * ret + batch.rewards[step];
      moments_.add_sample(Eigen::Matrix<double, 1, 1>(ret));
    }
  }
  const double std = std::sqrt(moments_.variance()(0) + epsilon_);
  for (float& r : batch.rewards) r = static_cast<float>(r / std);
}

void RewardScaler::restore(RunningMoments moments) {
  if (moments.size() != 1) {
    throw std::invalid_argument("reward scaler: saved moments must have one feature");
  }
  moments_ = std::move(moments);
}

}  // namespace eco::learn
