#pragma once
// A rollout worker's episode: one task run in this process's SUMO with the given actor, its
// transitions collected for the trainer and its traffic measured as an evaluation would.
#include <functional>

#include "emissions/fleet_emissions.hpp"
#include "eval/eval_config.hpp"
#include "learn/rollout_batch.hpp"
#include "rl/actor.hpp"
#include "rl/rollout.hpp"
#include "scenario/routes.hpp"
#include "sumo/episode.hpp"
#include "sumo/simulation.hpp"
#include "training/task_plan.hpp"

namespace eco::training {

struct RolloutOutcome {
  learn::RolloutBatch batch;  // raw observations
  sumo::EpisodeResult episode;
  long decisions = 0;
};

class RolloutRunner {
 public:
  // `evaluation`: the episodes' timing, emission fleet and drivers, as an evaluation runs them.
  // `gamma`: the learner's discount, for the rewards within an action's span
  // (rl::RolloutCollector). `av_type`: the SUMO vehicle type of the AVs (the generated suites' "av"
  // by default; other networks name theirs).
  RolloutRunner(const eval::EvalConfig& evaluation, rl::RewardWeights reward, double gamma,
                std::string av_type = scenario::kAvType);
  // `on_step` runs after every step (a heartbeat); returning false abandons the episode.
  RolloutOutcome run(const TaskSpec& task, const rl::Actor& actor,
                     std::function<bool()> on_step = {});

 private:
  eval::EvalConfig evaluation_;
  rl::RewardWeights reward_;
  double gamma_;
  std::string av_type_;
  emissions::FleetEmissions emissions_;
  sumo::Simulation simulation_;
};

}  // namespace eco::training
