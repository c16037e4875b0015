#pragma once
// The PPO objective on one minibatch and its gradients:
//   total = policy + value_coef * value - entropy_coef * entropy
//   policy  = -mean_i min(r_i A_i, clip(r_i, 1 - eps, 1 + eps) A_i),  r_i = exp(logp_i - old_i)
//   value   = mean_i (V_i - R_i)^2, or with value clipping
//             mean_i max((V_i - R_i)^2, (V_old_i + clip(V_i - V_old_i, -c, c) - R_i)^2)
//   entropy = entropy of the Gaussian (state-independent)
#include <Eigen/Core>

#include "learn/gaussian_policy.hpp"
#include "learn/mlp.hpp"
#include "learn/ppo_config.hpp"

namespace eco::learn {

// Samples are columns, as everywhere in this library.
struct Minibatch {
  Eigen::MatrixXf observations;  // obs_size x m
  Eigen::MatrixXf actions;       // action_size x m
  Eigen::RowVectorXf old_log_probs;
  Eigen::RowVectorXf advantages;  // already normalised if the config asks for it
  Eigen::RowVectorXf returns;     // critic targets
  Eigen::RowVectorXf old_values;  // critic values at sampling time (for value clipping)
};

struct LossTerms {
  double total = 0;
  double policy = 0;
  double value = 0;
  double entropy = 0;
  double approx_kl = 0;      // mean (r - 1) - log r: unbiased and never negative
  double clip_fraction = 0;  // share of samples with |r - 1| > clip_range
};

class PpoLoss {
 public:
  explicit PpoLoss(const PpoConfig& config) : config_(config) {}

  // Evaluates the loss; adds its gradient w.r.t. the actor's flat parameters to `actor_grad`
  // when `train_actor` (else leaves it alone), and w.r.t. the critic's to `critic_grad`.
  LossTerms evaluate(const GaussianPolicy& actor, const Mlp& critic, const Minibatch& mb,
                     bool train_actor, Eigen::Ref<Eigen::VectorXf> actor_grad,
                     Eigen::Ref<Eigen::VectorXf> critic_grad);

 private:
  PpoConfig config_;
  GaussianBatch actor_batch_;
  MlpActivations critic_acts_;
  Eigen::RowVectorXf dlog_prob_;
  Eigen::RowVectorXf dvalue_;
};

}  // namespace eco::learn
