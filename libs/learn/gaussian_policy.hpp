#pragma once
// The PPO actor: a diagonal Gaussian whose mean is an MLP of the (normalised) observation and
// whose log standard deviation is a learned vector independent of the state. Its flat parameter
// vector is the mean network's parameters followed by log_std.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "learn/mlp.hpp"
#include "learn/normal.hpp"

namespace eco::learn {

// Buffers of one batch evaluation, reused between minibatches of the same size.
struct GaussianBatch {
  MlpActivations mean_acts;
  Eigen::RowVectorXf log_prob;  // one per sample (column)
  Eigen::MatrixXf mean_grad;    // backward scratch
};

class GaussianPolicy {
 public:
  // `layer_sizes` = {observations, hidden..., actions}.
  GaussianPolicy(std::vector<int> layer_sizes, const MlpInit& init, std::uint64_t seed,
                 float initial_log_std = 0.0f);
  GaussianPolicy(Mlp mean_net, Eigen::VectorXf log_std);

  const Mlp& mean_net() const { return mean_net_; }
  const Eigen::VectorXf& log_std() const { return log_std_; }
  int observation_size() const { return mean_net_.input_size(); }
  int action_size() const { return mean_net_.output_size(); }

  Eigen::Index parameter_count() const { return mean_net_.parameter_count() + log_std_.size(); }
  Eigen::VectorXf parameters() const;
  // Throws std::invalid_argument on a wrong length or a non-finite value.
  void set_parameters(const Eigen::Ref<const Eigen::VectorXf>& flat);

  // The deterministic action (the mean), allocation-free with a workspace from the mean net.
  const Eigen::VectorXf& mean(const Eigen::Ref<const Eigen::VectorXf>& obs,
                              MlpWorkspace& ws) const {
    return mean_net_.forward_one(obs, ws);
  }
  // A stochastic action mean + std * noise; `log_prob` receives its log-density.
  void sample(const Eigen::Ref<const Eigen::VectorXf>& obs, MlpWorkspace& ws, NormalSampler& noise,
              Eigen::Ref<Eigen::VectorXf> action, float& log_prob) const;

  // Entropy of the distribution in nats (the same for every state).
  double entropy() const;

  // Log-densities of `actions` (action_size x N) under the policy at `obs` (obs_size x N),
  // into batch.log_prob; keeps what the backward pass needs.
  void log_prob(const Eigen::Ref<const Eigen::MatrixXf>& obs,
                const Eigen::Ref<const Eigen::MatrixXf>& actions, GaussianBatch& batch) const;
  // Adds to `grad` (the flat layout) the gradient of
  //   sum_i dlog_prob(i) * log_prob_i + dentropy * entropy
  // for the batch last passed to log_prob().
  void backward(GaussianBatch& batch, const Eigen::Ref<const Eigen::MatrixXf>& actions,
                const Eigen::Ref<const Eigen::RowVectorXf>& dlog_prob, double dentropy,
                Eigen::Ref<Eigen::VectorXf> grad) const;

 private:
  Mlp mean_net_;
  Eigen::VectorXf log_std_;
};

}  // namespace eco::learn
