#pragma once
// The trainer's learning state: the PPO actor-critic, its optimisers and the observation
// normaliser, advanced one iteration per batch of task results. Version v of the policy is the
// one after v updates; tasks of iteration v are rolled out with it.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "learn/policy_file.hpp"
#include "learn/ppo_trainer.hpp"
#include "learn/reward_scaler.hpp"
#include "training/training_config.hpp"
#include "training/wire.hpp"

namespace eco::training {

struct IterationReport {
  std::uint32_t iteration = 0;  // the version that was rolled out
  learn::PpoStats ppo;
  std::size_t segments = 0;
  double mean_return = 0.0;  // undiscounted reward per AV segment
  // Means over the iteration's episodes, as an evaluation measures them.
  double co2_g_per_veh = 0.0;
  double mean_speed_m_s = 0.0;
  double throughput_veh_h = 0.0;
  std::uint64_t env_steps = 0;
  std::uint64_t decisions = 0;
  double rollout_wall_s = 0.0;
  double update_wall_s = 0.0;
};

class Learner {
 public:
  // Fresh networks, or those of config.initial_policy; throws std::runtime_error naming that
  // file where it cannot start this run (another method, network shape or nominal controller).
  explicit Learner(const TrainingConfig& config);

  std::uint32_t version() const { return static_cast<std::uint32_t>(ppo_.iteration()); }
  // The current policy as its file holds it; the critic only where asked (checkpoints).
  learn::PolicyBundle policy(bool with_critic = false) const;

  // One PPO iteration from the results of every task of this version, in task order (the
  // batch, and so the update, does not depend on which worker ran which task).
  IterationReport update(const std::vector<TaskResult>& results, double rollout_wall_s);

  // A checkpoint folder: the policy file with its critic, and the optimiser state. Written to a
  // staging folder and renamed, so a kill at any moment leaves the previous checkpoint whole.
  void save_checkpoint(const std::filesystem::path& dir) const;
  // Throws learn::PolicyFileError or std::runtime_error naming what is wrong.
  void load_checkpoint(const std::filesystem::path& dir);

 private:
  Learner(const TrainingConfig& config, std::optional<learn::PolicyBundle> initial);

  TrainingConfig config_;
  learn::PpoTrainer ppo_;
  learn::ObservationNormalizer normalizer_;
  learn::RewardScaler reward_scaler_;  // used with ppo.scale_rewards
};

}  // namespace eco::training
