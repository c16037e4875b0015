#pragma once
// Optional reward scaling (ppo.scale_rewards), as SB3's VecNormalize norm_reward: rewards are
// divided by the running standard deviation of the discounted return, so the critic's targets
// keep a similar scale whatever the reward units. Each segment of a batch is one stream of
// returns from 0, ret_k = γ^d(k−1) · ret_(k−1) + r_k with d the environment steps a step spans
// (the semi-MDP discount of learn/gae.hpp). A whole batch's returns enter the moments before any
// of its rewards is divided (VecNormalize does both step by step). The moments run on across
// batches; the learner checkpoints them.
#include "learn/rollout_batch.hpp"
#include "learn/running_moments.hpp"

namespace eco::learn {

class RewardScaler {
 public:
  explicit RewardScaler(double gamma, double epsilon = 1e-8);

  // Adds the batch's discounted returns to the moments, then divides each of its rewards by
  // their standard deviation.
  void scale(RolloutBatch& batch);

  const RunningMoments& moments() const { return moments_; }
  // Restores saved moments (a checkpoint); throws std::invalid_argument if not one feature.
  void restore(RunningMoments moments);

 private:
  double gamma_;
  double epsilon_;
  RunningMoments moments_{1};
};

}  // namespace eco::learn
