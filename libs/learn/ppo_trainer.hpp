#pragma once
// PPO updates of an actor-critic pair from rollout batches. One update() is one PPO iteration:
// values and GAE over the batch, then `epochs` passes of shuffled minibatches, each a clipped
// gradient step of the actor's and the critic's Adam. During the first
// `critic_warmup_iterations` updates only the critic learns.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "learn/adam.hpp"
#include "learn/gaussian_policy.hpp"
#include "learn/mlp.hpp"
#include "learn/policy_file.hpp"
#include "learn/ppo_config.hpp"
#include "learn/ppo_loss.hpp"
#include "learn/rollout_batch.hpp"

namespace eco::learn {

// Means over all minibatch steps of one update, except explained variance (of the batch).
struct PpoStats {
  double policy_loss = 0;
  double value_loss = 0;
  double entropy = 0;
  double approx_kl = 0;
  double clip_fraction = 0;
  // 1 - Var(returns - values) / Var(returns), with the values the batch was collected with.
  double explained_variance = 0;
  double grad_norm = 0;  // before clipping
  bool actor_trained = false;
  long minibatch_steps = 0;  // below epochs × minibatches where target_kl ended the update
  std::size_t sample_count = 0;
};

// {inputs, hidden..., outputs}: the layer sizes of a network of the config.
std::vector<int> network_layers(int inputs, const std::vector<int>& hidden, int outputs);

// Networks shaped by the config: actor {obs, actor_hidden..., actions}, critic
// {obs, critic_hidden..., 1}, seeded from config.seed.
GaussianPolicy make_actor(const PpoConfig& config, int observation_size, int action_size);
Mlp make_critic(const PpoConfig& config, int observation_size);

class PpoTrainer {
 public:
  PpoTrainer(const PpoConfig& config, int observation_size, int action_size);
  PpoTrainer(const PpoConfig& config, GaussianPolicy actor, Mlp critic);

  // Throws BatchError if the batch is invalid or does not fit the networks.
  PpoStats update(const RolloutBatch& batch);

  const GaussianPolicy& actor() const { return actor_; }
  const Mlp& critic() const { return critic_; }
  const PpoConfig& config() const { return config_; }
  // Updates done so far (warm-up included): the version of the current weights.
  long iteration() const { return iteration_; }

  // The current weights as a policy to save or publish: version = iteration(), the training
  // configuration as YAML, and the normaliser the rollouts used.
  PolicyBundle snapshot(std::string kind, const ObservationNormalizer& normalizer) const;

  // For learning-rate schedules (e.g. linear decay), set between updates.
  void set_learning_rates(double actor, double critic);

  // The optimisers' state as bytes, and the way back: with the actor, critic and iteration of a
  // checkpoint, restore() makes the next update() exactly the one an uninterrupted run would
  // make. Throws std::invalid_argument for state that does not fit these networks.
  std::string optimizer_state() const;
  void restore(const GaussianPolicy& actor, const Mlp& critic, const std::string& optimizer_state,
               long iteration);

  // Critic values of the columns of `observations`.
  Eigen::RowVectorXf values(const Eigen::Ref<const Eigen::MatrixXf>& observations);

 private:
  void gather(const RolloutBatch& batch, std::span<const std::size_t> indices,
              std::span<const float> advantages, std::span<const float> returns,
              std::span<const float> values);
  void shuffle(std::vector<std::size_t>& order);

  PpoConfig config_;
  GaussianPolicy actor_;
  Mlp critic_;
  Eigen::VectorXf actor_params_;
  Eigen::VectorXf critic_params_;
  Adam actor_adam_;
  Adam critic_adam_;
  PpoLoss loss_;
  Rng shuffle_rng_;
  Minibatch minibatch_;
  Eigen::VectorXf grad_;  // [actor | critic], clipped as one vector
  MlpActivations value_acts_;
  long iteration_ = 0;
};

}  // namespace eco::learn
