#include "training/training_config.hpp"

#include <utility>

#include "common/files.hpp"
#include "common/rng.hpp"
#include "config/yaml_section.hpp"
#include "service/service_config.hpp"

namespace eco::training {

namespace {

// The shared `ppo:` section with the run's own keys in place of the file's; a run that sizes
// its minibatches one way drops the file's other way.
config::Section over(const config::Section& shared, const config::Section& own) {
  YAML::Node merged = YAML::Clone(shared.node());
  for (const auto& entry : own.node()) merged[entry.first.Scalar()] = entry.second;
  for (const auto& [mine, other] : {std::pair{"minibatch_count", "minibatch_size"},
                                    std::pair{"minibatch_size", "minibatch_count"}}) {
    if (own.has(mine) && !own.has(other)) merged.remove(other);
  }
  return config::Section(merged, shared.file() + " with the ppo: keys of " + own.file(), "ppo");
}

}  // namespace

TrainingConfig load_training_config(const std::filesystem::path& file) {
  const config::Section root = config::load_file(file);
  TrainingConfig c;
  c.source = std::filesystem::absolute(file);
  c.text = read_text_file(file);
  c.run_id = root.text("run_id");
  if (c.run_id.empty() || c.run_id.find_first_of("/\\ \t\n") != std::string::npos) {
    throw root.error("run_id", "must be a non-empty name without spaces or slashes");
  }
  c.kind = rl::parse_policy_kind(root.choice("method", {"mrtl", "mtl"}));
  c.seed = static_cast<std::uint64_t>(root.integer("seed", {0, 9.0e15}));
  c.penetration = root.number("penetration", {0.0, 1.0});
  c.iterations = static_cast<int>(root.integer("iterations", {1, 100000}));
  c.episodes_per_iteration = static_cast<int>(root.integer("episodes_per_iteration", {1, 1024}));
  c.checkpoint_every = static_cast<int>(root.integer_or("checkpoint_every", {1, 100000}, 10));
  c.snapshot_every = static_cast<int>(root.integer_or("snapshot_every", {0, 100000}, 0));
  if (root.has("initial_policy")) {
    c.initial_policy = service::config_relative(root, root.text("initial_policy"));
  }

  const std::string evaluation = root.text("evaluation");
  c.evaluation = eval::load_eval_config(service::config_relative(root, evaluation));
  const config::Section episode = root.section_or_empty("episode");
  c.evaluation.timing.horizon_s =
      episode.number_or("horizon_s", {10.0, 100000.0}, c.evaluation.timing.horizon_s);
  episode.reject_unknown_keys();

  const config::Section reward = root.section_or_empty("reward");
  c.reward.speed = reward.number_or("speed", {-100.0, 100.0}, c.reward.speed);
  c.reward.co2_g = reward.number_or("co2_g", {-1000.0, 1000.0}, c.reward.co2_g);
  c.reward_scale = reward.number_or("scale", {1e-6, 1e6}, c.reward_scale);
  c.reward.stop_penalty = reward.number_or("stop_penalty", {0.0, 1000.0}, c.reward.stop_penalty);
  c.reward.stop_threshold_m_s =
      reward.number_or("stop_threshold_m_s", {0.01, 20.0}, c.reward.stop_threshold_m_s);
  c.reward.time_cost = reward.number_or("time_cost", {0.0, 1000.0}, c.reward.time_cost);
  const std::string credit = reward.choice_or("credit", {"ego", "lane", "platoon"}, "ego");
  c.reward.credit = credit == "lane"      ? rl::RewardCredit::lane
                    : credit == "platoon" ? rl::RewardCredit::platoon
                                          : rl::RewardCredit::ego;
  c.reward.span = reward.choice_or("span", {"stop_line", "trip"}, "stop_line") == "trip"
                      ? rl::RewardSpan::trip
                      : rl::RewardSpan::stop_line;
  reward.reject_unknown_keys();

  // PPO hyperparameters inline, or shared by several runs in a file of their own; with both,
  // the run's `ppo:` keys replace the file's (one run's change on shared settings).
  if (!root.has("ppo") && !root.has("ppo_file")) {
    throw root.error("ppo", "give a ppo: section, a ppo_file:, or both");
  }
  config::Section ppo =
      root.has("ppo_file")
          ? config::load_file(service::config_relative(root, root.text("ppo_file"))).section("ppo")
          : root.section("ppo");
  if (root.has("ppo_file") && root.has("ppo")) ppo = over(ppo, root.section("ppo"));
  if (ppo.has("seed")) throw ppo.error("seed", "the run's seed is the top-level seed: key");
  c.ppo = learn::read_ppo_config(ppo);
  c.ppo.seed = derive_seed(c.seed, "ppo");

  const config::Section workers = root.section_or_empty("workers");
  c.workers.local = static_cast<int>(workers.integer_or("local", {0, 256}, c.workers.local));
  c.workers.timeout_s = workers.number_or("timeout_s", {1.0, 3600.0}, c.workers.timeout_s);
  c.workers.chunk_floats =
      static_cast<int>(workers.integer_or("chunk_floats", {1000, 1000000}, c.workers.chunk_floats));
  workers.reject_unknown_keys();

  c.dds = service::read_dds_options(root, "eco-trainer");
  root.reject_unknown_keys();
  return c;
}

}  // namespace eco::training
