#include "learn/reward_scaler.hpp"

#include <cmath>
#include <stdexcept>

namespace eco::learn {

RewardScaler::RewardScaler(double gamma, std::size_t env_count, double epsilon)
    : gamma_(gamma), epsilon_(epsilon), returns_(env_count, 0.0) {
  if (!(gamma >= 0 && gamma <= 1) || !(epsilon > 0)) {
    throw std::invalid_argument("reward scaler: gamma in [0, 1] and epsilon > 0 needed");
  }
}

float RewardScaler::scale(std::size_t env, float reward, bool episode_end) {
  double& ret = returns_.at(env);
  ret = gamma_ * ret + reward;
  moments_.add_sample(Eigen::Matrix<double, 1, 1>(ret));
  if (episode_end) ret = 0.0;
  return static_cast<float>(reward / std::sqrt(moments_.variance()(0) + epsilon_));
}

}  // namespace eco::learn
