#pragma once
// eco-rollout-worker --bench: the rollout path's speed on any network, without a trainer:
// episodes with the configured actor (untrained unless a policy file is given), printing env
// steps/s, AV decisions/s and vehicle-updates/s.
#include <filesystem>
#include <string>

#include "training/training_config.hpp"

namespace eco::trainer_service {

struct BenchOptions {
  std::filesystem::path net, routes, policy;
  std::string av_type = "av";
  int episodes = 3;
  double horizon_s = 1000.0;
};

int run_rollout_bench(const training::TrainingConfig& config, const BenchOptions& options);

}  // namespace eco::trainer_service
