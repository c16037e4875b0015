#include "training/rollout_runner.hpp"

namespace eco::training {

RolloutRunner::RolloutRunner(const eval::EvalConfig& evaluation, rl::RewardWeights reward,
                             double gamma, std::string av_type)
    : evaluation_(evaluation),
      reward_(reward),
      gamma_(gamma),
      av_type_(std::move(av_type)),
      emissions_(emissions::FleetEmissions::from_config(evaluation.fleet_config)) {}

RolloutOutcome RolloutRunner::run(const TaskSpec& task, const rl::Actor& actor,
                                  std::function<bool()> on_step) {
  sumo::EpisodeSpec spec;
  spec.net_file = task.net_file;
  spec.route_file = task.route_file;
  spec.approach_edge = task.approach_edge;
  spec.seed = task.sumo_seed;
  eval::apply_episode_settings(evaluation_, spec);
  spec.av_type = av_type_;
  spec.on_step = std::move(on_step);
  rl::RolloutCollector collector(actor, reward_, gamma_, av_type_, evaluation_.timing.step_s,
                                 emissions_, task.sampler_seed);
  sumo::EpisodeRunner runner(simulation_, emissions_);
  RolloutOutcome out;
  out.episode = runner.run(spec, &collector);
  out.batch = collector.finish();
  out.decisions = collector.decisions();
  return out;
}

}  // namespace eco::training
