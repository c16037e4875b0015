#pragma once
// configs/training/*.yaml: one training run of MRTL or MTL. Every hyperparameter of PPO lives in
// its `ppo:` section (learn::PpoConfig); the episode settings and the nominal controller come
// from the evaluation config it names, so training and evaluation drive the same episodes.
#include <cstdint>
#include <filesystem>
#include <string>

#include "dds/participant.hpp"
#include "eval/eval_config.hpp"
#include "learn/ppo_config.hpp"
#include "rl/actor.hpp"
#include "rl/rollout.hpp"

namespace eco::training {

struct WorkerSettings {
  int local = 2;             // rollout worker processes the trainer starts itself
  double timeout_s = 20.0;   // a worker silent this long is presumed dead
  int chunk_floats = 16000;  // floats per RolloutChunk sample
};

struct TrainingConfig {
  std::string run_id;
  rl::PolicyKind kind = rl::PolicyKind::mrtl;
  std::uint64_t seed = 0;
  double penetration = 0.2;  // trains on the catalog's training split at this penetration
  int iterations = 400;
  int episodes_per_iteration = 12;
  int checkpoint_every = 10;
  // Every this many iterations the policy is also kept as snapshots/iter-NNNNNN.eco, for the
  // choice of the shipped one among them (deploy/select_policy.sh); 0: none.
  int snapshot_every = 0;
  // A trained policy the run starts from (its actor, log-std, observation normaliser and, where
  // the file has one, critic) instead of fresh networks: fine-tuning it on this run's scenarios.
  // Empty: fresh networks seeded from `seed`.
  std::filesystem::path initial_policy;
  eval::EvalConfig evaluation;  // with the training horizon applied
  rl::RewardWeights reward;
  // The learner's rewards are the paper's times this (a fixed scale keeps the critic's targets
  // near unit size without changing which policy is best); logs report the paper's units.
  double reward_scale = 1.0;
  learn::PpoConfig ppo;
  WorkerSettings workers;
  dds::ParticipantOptions dds;
  std::filesystem::path source;  // the file itself
  std::string text;              // its contents, stored in every policy file and checkpoint
};

// Throws config::ConfigError naming the file, key and what is allowed.
TrainingConfig load_training_config(const std::filesystem::path& file);

}  // namespace eco::training
