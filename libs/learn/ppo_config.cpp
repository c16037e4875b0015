#include "learn/ppo_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace eco::learn {
namespace {

std::vector<int> layer_list(const config::Section& s, std::string_view key,
                            const std::vector<int>& fallback) {
  if (!s.has(key)) return fallback;
  std::vector<int> out;
  for (double x : s.number_list(key, {1, 4096})) {
    if (std::floor(x) != x) throw s.error(key, "layer sizes must be whole numbers");
    out.push_back(static_cast<int>(x));
  }
  return out;
}

std::string yaml_list(const std::vector<int>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
  return out + "]";
}

}  // namespace

PpoConfig read_ppo_config(const config::Section& s) {
  PpoConfig c;
  c.gamma = s.number_or("gamma", {0, 1}, c.gamma);
  c.gae_lambda = s.number_or("gae_lambda", {0, 1}, c.gae_lambda);
  c.clip_range = s.number_or("clip_range", {1e-3, 10}, c.clip_range);
  c.epochs = static_cast<int>(s.integer_or("epochs", {1, 1000}, c.epochs));
  if (s.has("minibatch_count") && s.has("minibatch_size")) {
    throw s.error("minibatch_size", "give minibatch_count or minibatch_size, not both");
  }
  if (s.has("minibatch_size")) {
    c.minibatch_size = static_cast<int>(s.integer("minibatch_size", {1, 1e7}));
    c.minibatch_count = 0;
  } else {
    c.minibatch_count =
        static_cast<int>(s.integer_or("minibatch_count", {1, 1e6}, PpoConfig{}.minibatch_count));
    c.minibatch_size = 0;
  }
  c.value_coef = s.number_or("value_coef", {0, 1e3}, c.value_coef);
  c.entropy_coef = s.number_or("entropy_coef", {0, 10}, c.entropy_coef);
  c.max_grad_norm = s.number_or("max_grad_norm", {1e-6, 1e6}, c.max_grad_norm);
  c.adam_eps = s.number_or("adam_eps", {1e-12, 1}, c.adam_eps);
  // One shared rate, which either network's own key may override.
  const double lr = s.number_or("learning_rate", {0, 1}, c.actor_learning_rate);
  c.actor_learning_rate = s.number_or("actor_learning_rate", {0, 1}, lr);
  c.critic_learning_rate = s.number_or("critic_learning_rate", {0, 1}, lr);
  c.learning_rate_schedule =
      s.choice_or("learning_rate_schedule", {"constant", "linear"}, "constant") == "linear"
          ? PpoConfig::LearningRateSchedule::linear
          : PpoConfig::LearningRateSchedule::constant;
  c.normalize_advantages = s.boolean_or("normalize_advantages", c.normalize_advantages);
  c.value_clip_range = s.number_or("value_clip_range", {0, 1e6}, c.value_clip_range);
  c.target_kl = s.number_or("target_kl", {0, 10}, c.target_kl);
  c.actor_hidden = layer_list(s, "actor_hidden", c.actor_hidden);
  c.critic_hidden = layer_list(s, "critic_hidden", c.critic_hidden);
  c.zero_init_last_actor_layer =
      s.boolean_or("zero_init_last_actor_layer", c.zero_init_last_actor_layer);
  c.initial_log_std = s.number_or("initial_log_std", {-10, 5}, c.initial_log_std);
  c.learn_log_std = s.boolean_or("learn_log_std", c.learn_log_std);
  c.critic_warmup_iterations = static_cast<int>(
      s.integer_or("critic_warmup_iterations", {0, 1e6}, c.critic_warmup_iterations));
  c.normalize_observations = s.boolean_or("normalize_observations", c.normalize_observations);
  c.observation_clip = s.number_or("observation_clip", {1e-3, 1e6}, c.observation_clip);
  c.scale_rewards = s.boolean_or("scale_rewards", c.scale_rewards);
  // Seeds up to 2^53 survive the trip through YAML's double-valued numbers exactly.
  c.seed = static_cast<std::uint64_t>(s.integer_or("seed", {0, 9007199254740992.0}, 0));
  s.reject_unknown_keys();
  return c;
}

LearningRates learning_rates_at(const PpoConfig& c, long iteration, long iterations) {
  if (c.learning_rate_schedule == PpoConfig::LearningRateSchedule::constant || iterations <= 0) {
    return {c.actor_learning_rate, c.critic_learning_rate};
  }
  const double left =
      std::clamp(1.0 - static_cast<double>(iteration) / static_cast<double>(iterations), 0.0, 1.0);
  return {c.actor_learning_rate * left, c.critic_learning_rate * left};
}

PpoConfig load_ppo_config(const std::filesystem::path& file) {
  // Other top-level sections belong to other readers, so only `ppo:` is checked for strays.
  return read_ppo_config(config::load_file(file).section("ppo"));
}

std::string to_yaml(const PpoConfig& c) {
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "ppo:\n"
      << "  gamma: " << c.gamma << "\n"
      << "  gae_lambda: " << c.gae_lambda << "\n"
      << "  clip_range: " << c.clip_range << "\n"
      << "  epochs: " << c.epochs << "\n";
  if (c.minibatch_size > 0) {
    out << "  minibatch_size: " << c.minibatch_size << "\n";
  } else {
    out << "  minibatch_count: " << c.minibatch_count << "\n";
  }
  out << "  value_coef: " << c.value_coef << "\n"
      << "  entropy_coef: " << c.entropy_coef << "\n"
      << "  max_grad_norm: " << c.max_grad_norm << "\n"
      << "  adam_eps: " << c.adam_eps << "\n"
      << "  actor_learning_rate: " << c.actor_learning_rate << "\n"
      << "  critic_learning_rate: " << c.critic_learning_rate << "\n";
  // Written only where it is not the default, so that a run of a config without the key records
  // the same text as before the key existed.
  if (c.learning_rate_schedule == PpoConfig::LearningRateSchedule::linear) {
    out << "  learning_rate_schedule: linear\n";
  }
  out << "  normalize_advantages: " << (c.normalize_advantages ? "true" : "false") << "\n"
      << "  value_clip_range: " << c.value_clip_range << "\n"
      << "  target_kl: " << c.target_kl << "\n"
      << "  actor_hidden: " << yaml_list(c.actor_hidden) << "\n"
      << "  critic_hidden: " << yaml_list(c.critic_hidden) << "\n"
      << "  zero_init_last_actor_layer: " << (c.zero_init_last_actor_layer ? "true" : "false")
      << "\n"
      << "  initial_log_std: " << c.initial_log_std << "\n";
  if (!c.learn_log_std) out << "  learn_log_std: false\n";  // as learning_rate_schedule above
  out << "  critic_warmup_iterations: " << c.critic_warmup_iterations << "\n"
      << "  normalize_observations: " << (c.normalize_observations ? "true" : "false") << "\n"
      << "  observation_clip: " << c.observation_clip << "\n"
      << "  scale_rewards: " << (c.scale_rewards ? "true" : "false") << "\n"
      << "  seed: " << c.seed << "\n";
  return out.str();
}

}  // namespace eco::learn
