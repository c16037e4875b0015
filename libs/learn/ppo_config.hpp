#pragma once
// Every PPO hyperparameter in one place, read from the `ppo:` section of a training config
// (see configs/training/ppo-defaults.yaml) with ranges checked and unknown keys refused.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "config/yaml_section.hpp"

namespace eco::learn {

struct PpoConfig {
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip_range = 0.2;
  int epochs = 10;
  // Exactly one of the two is positive: a fixed number of minibatches per epoch, or a fixed
  // minibatch size (the last minibatch of an epoch takes the remainder).
  int minibatch_count = 4;
  int minibatch_size = 0;
  double value_coef = 0.5;
  double entropy_coef = 0.0;
  double max_grad_norm = 0.5;
  double adam_eps = 1e-5;
  double actor_learning_rate = 0.005;
  double critic_learning_rate = 0.005;
  // constant: the rates above throughout. linear: both fall with the iterations left, from the
  // rates above at iteration 0 to 1/N of them at the last of the run's N (Stable-Baselines3's
  // linear schedule), so that late updates refine the policy instead of carrying it on.
  enum class LearningRateSchedule { constant, linear };
  LearningRateSchedule learning_rate_schedule = LearningRateSchedule::constant;
  bool normalize_advantages = true;  // per minibatch
  // 0 leaves the value loss unclipped; otherwise the value may move at most this far from its
  // value at sampling time before the loss stops rewarding it (as in PPO2).
  double value_clip_range = 0.0;
  // 0 is off. Otherwise an update stops, before the step of the minibatch that shows it, once
  // the approximate KL between the sampling policy and the updated one exceeds 1.5 × this
  // (Stable-Baselines3's target_kl): a large learning rate then cannot carry the policy far from
  // the one whose samples it learns from.
  double target_kl = 0.0;
  std::vector<int> actor_hidden = {128, 128, 128};
  std::vector<int> critic_hidden = {128, 128, 128};
  bool zero_init_last_actor_layer = true;
  double initial_log_std = 0.0;
  // false: the log-std stays where it starts (initial_log_std, or an initial policy's), so the
  // policy gradient can raise the return only by moving the mean action, the one an evaluation
  // drives; with it learned, most of a return's rise can be exploring less
  // (docs/findings.md, *What a training return's rise is made of*).
  bool learn_log_std = true;
  // The first iterations train only the critic, with the actor frozen, so the advantages the
  // actor first learns from come from a critic that already fits the nominal controller.
  int critic_warmup_iterations = 30;
  // Rollout-side settings that belong with the run.
  bool normalize_observations = true;
  double observation_clip = 10.0;
  bool scale_rewards = false;
  std::uint64_t seed = 0;

  // Test-only: -1 makes the optimiser climb the loss instead of descending it, so a test can
  // show that learning depends on the gradient's direction. Not read from YAML.
  float gradient_sign = 1.0f;
};

PpoConfig read_ppo_config(const config::Section& ppo);
// The actor's and the critic's rates at `iteration` (0-based) of a run of `iterations`.
struct LearningRates {
  double actor = 0.0;
  double critic = 0.0;
};
LearningRates learning_rates_at(const PpoConfig& config, long iteration, long iterations);
// Reads the `ppo:` section of a YAML file; the file may hold other sections too.
PpoConfig load_ppo_config(const std::filesystem::path& file);
// The configuration as a `ppo:` YAML section that read_ppo_config reads back to the same values;
// stored in policy files so a policy always says how it was trained.
std::string to_yaml(const PpoConfig& config);

}  // namespace eco::learn
