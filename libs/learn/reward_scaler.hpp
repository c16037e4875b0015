#pragma once
// Optional reward scaling: rewards are divided by the running standard deviation of the
// discounted return, so the critic's targets keep a similar scale whatever the reward units.
// Each parallel environment keeps its own discounted return; the moments are shared and, like
// the observation normaliser's, mergeable across workers.
#include <vector>

#include "learn/running_moments.hpp"

namespace eco::learn {

class RewardScaler {
 public:
  RewardScaler(double gamma, std::size_t env_count, double epsilon = 1e-8);

  // Accumulates env's discounted return and returns reward / std(return). `episode_end` resets
  // that env's return after this reward.
  float scale(std::size_t env, float reward, bool episode_end);

  const RunningMoments& moments() const { return moments_; }
  void merge(const RunningMoments& worker) { moments_.add(worker); }

 private:
  double gamma_;
  double epsilon_;
  std::vector<double> returns_;
  RunningMoments moments_{1};
};

}  // namespace eco::learn
