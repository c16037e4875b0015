#include "learn/ppo_trainer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "learn/gae.hpp"

namespace eco::learn {
namespace {

double explained_variance(std::span<const float> values, std::span<const float> returns) {
  const auto n = static_cast<double>(returns.size());
  if (n < 2) return 0.0;
  double mean_r = 0, mean_e = 0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    mean_r += returns[i];
    mean_e += returns[i] - values[i];
  }
  mean_r /= n;
  mean_e /= n;
  double var_r = 0, var_e = 0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    var_r += (returns[i] - mean_r) * (returns[i] - mean_r);
    const double e = returns[i] - values[i] - mean_e;
    var_e += e * e;
  }
  return var_r > 0 ? 1.0 - var_e / var_r : 0.0;
}

void normalize(Eigen::RowVectorXf& x) {
  if (x.size() < 2) return;
  const double mean = x.cast<double>().mean();
  const double var = (x.cast<double>().array() - mean).square().sum() / (x.size() - 1.0);
  x = ((x.cast<double>().array() - mean) / (std::sqrt(var) + 1e-8)).cast<float>().matrix();
}

}  // namespace

std::vector<int> network_layers(int inputs, const std::vector<int>& hidden, int outputs) {
  std::vector<int> sizes = {inputs};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(outputs);
  return sizes;
}

GaussianPolicy make_actor(const PpoConfig& c, int observation_size, int action_size) {
  MlpInit init;
  init.output_gain = 0.01f;  // small initial actions when the last layer is not zeroed
  init.zero_output_layer = c.zero_init_last_actor_layer;
  return GaussianPolicy(network_layers(observation_size, c.actor_hidden, action_size), init,
                        derive_seed(c.seed, "actor"), static_cast<float>(c.initial_log_std));
}

Mlp make_critic(const PpoConfig& c, int observation_size) {
  MlpInit init;
  init.output_gain = 1.0f;
  return Mlp(network_layers(observation_size, c.critic_hidden, 1), init,
             derive_seed(c.seed, "critic"));
}

PpoTrainer::PpoTrainer(const PpoConfig& config, int observation_size, int action_size)
    : PpoTrainer(config, make_actor(config, observation_size, action_size),
                 make_critic(config, observation_size)) {}

PpoTrainer::PpoTrainer(const PpoConfig& config, GaussianPolicy actor, Mlp critic)
    : config_(config),
      actor_(std::move(actor)),
      critic_(std::move(critic)),
      actor_params_(actor_.parameters()),
      critic_params_(critic_.parameters()),
      actor_adam_(actor_.parameter_count(),
                  {config.actor_learning_rate, 0.9, 0.999, config.adam_eps}),
      critic_adam_(critic_.parameter_count(),
                   {config.critic_learning_rate, 0.9, 0.999, config.adam_eps}),
      loss_(config),
      shuffle_rng_(derive_seed(config.seed, "minibatches")),
      grad_(actor_.parameter_count() + critic_.parameter_count()) {
  if (critic_.input_size() != actor_.observation_size() || critic_.output_size() != 1) {
    throw std::invalid_argument("the critic must map the actor's observations to one value");
  }
}

Eigen::RowVectorXf PpoTrainer::values(const Eigen::Ref<const Eigen::MatrixXf>& observations) {
  if (observations.cols() == 0) return {};
  critic_.forward(observations, value_acts_);
  return value_acts_.output().row(0);
}

PolicyBundle PpoTrainer::snapshot(std::string kind, const ObservationNormalizer& normalizer) const {
  return {std::move(kind), iteration_, actor_, critic_, normalizer, to_yaml(config_), ""};
}

void PpoTrainer::set_learning_rates(double actor, double critic) {
  if (!(actor >= 0) || !(critic >= 0)) throw std::invalid_argument("learning rates must be >= 0");
  actor_adam_.set_learning_rate(actor);
  critic_adam_.set_learning_rate(critic);
}

void PpoTrainer::shuffle(std::vector<std::size_t>& order) {
  for (std::size_t i = order.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(shuffle_rng_.uniform_int(0, static_cast<long>(i) - 1));
    std::swap(order[i - 1], order[j]);
  }
}

void PpoTrainer::gather(const RolloutBatch& b, std::span<const std::size_t> indices,
                        std::span<const float> advantages, std::span<const float> returns,
                        std::span<const float> values) {
  const auto m = static_cast<Eigen::Index>(indices.size());
  const int obs = b.observation_size;
  const int act = b.action_size;
  Minibatch& mb = minibatch_;
  mb.observations.resize(obs, m);
  mb.actions.resize(act, m);
  mb.old_log_probs.resize(m);
  mb.advantages.resize(m);
  mb.returns.resize(m);
  mb.old_values.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const std::size_t i = indices[static_cast<std::size_t>(k)];
    mb.observations.col(k) = Eigen::Map<const Eigen::VectorXf>(&b.observations[i * obs], obs);
    mb.actions.col(k) = Eigen::Map<const Eigen::VectorXf>(&b.actions[i * act], act);
    mb.old_log_probs(k) = b.log_probs[i];
    mb.advantages(k) = advantages[i];
    mb.returns(k) = returns[i];
    mb.old_values(k) = values[i];
  }
  if (config_.normalize_advantages) normalize(mb.advantages);
}

PpoStats PpoTrainer::update(const RolloutBatch& batch) {
  validate(batch);
  if (batch.observation_size != actor_.observation_size() ||
      batch.action_size != actor_.action_size()) {
    throw BatchError(
        "rollout batch has " + std::to_string(batch.observation_size) + " observations and " +
        std::to_string(batch.action_size) + " actions per step; the policy expects " +
        std::to_string(actor_.observation_size()) + " and " + std::to_string(actor_.action_size()));
  }
  const std::size_t n = batch.step_count();
  const int obs = batch.observation_size;
  PpoStats stats;
  stats.sample_count = n;
  if (n == 0) return stats;

  std::vector<float> step_values = batch.values;
  if (step_values.empty()) {
    const Eigen::RowVectorXf v = values(Eigen::Map<const Eigen::MatrixXf>(
        batch.observations.data(), obs, static_cast<Eigen::Index>(n)));
    step_values.assign(v.data(), v.data() + v.size());
  }
  Eigen::MatrixXf finals(obs, static_cast<Eigen::Index>(batch.segments.size()));
  for (std::size_t s = 0; s < batch.segments.size(); ++s) {
    finals.col(static_cast<Eigen::Index>(s)) =
        Eigen::Map<const Eigen::VectorXf>(batch.segments[s].final_observation.data(), obs);
  }
  const Eigen::RowVectorXf final_values = values(finals);
  const AdvantageEstimate gae =
      estimate_advantages(batch.rewards, batch.durations, step_values, batch.segments,
                          {final_values.data(), static_cast<std::size_t>(final_values.size())},
                          config_.gamma, config_.gae_lambda);
  stats.explained_variance = explained_variance(step_values, gae.returns);

  const bool train_actor = iteration_ >= config_.critic_warmup_iterations;
  stats.actor_trained = train_actor;
  const std::size_t minibatches =
      config_.minibatch_size > 0 ? (n + static_cast<std::size_t>(config_.minibatch_size) - 1) /
                                       static_cast<std::size_t>(config_.minibatch_size)
                                 : std::min(n, static_cast<std::size_t>(config_.minibatch_count));
  const Eigen::Index actor_n = actor_.parameter_count();
  const Eigen::Index critic_n = critic_.parameter_count();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Each update's minibatch order is its own stream, so a resumed run shuffles as the
  // uninterrupted one did without saving generator state.
  shuffle_rng_ =
      Rng(derive_seed(config_.seed, "minibatches", static_cast<std::uint64_t>(iteration_)));
  const double kl_limit = 1.5 * config_.target_kl;
  bool stop = false;
  for (int epoch = 0; epoch < config_.epochs && !stop; ++epoch) {
    shuffle(order);
    for (std::size_t k = 0; k < minibatches; ++k) {
      const std::size_t begin = config_.minibatch_size > 0
                                    ? k * static_cast<std::size_t>(config_.minibatch_size)
                                    : k * n / minibatches;
      const std::size_t end =
          config_.minibatch_size > 0
              ? std::min(n, begin + static_cast<std::size_t>(config_.minibatch_size))
              : (k + 1) * n / minibatches;
      gather(batch, std::span(order).subspan(begin, end - begin), gae.advantages, gae.returns,
             step_values);
      grad_.setZero();
      const LossTerms t = loss_.evaluate(actor_, critic_, minibatch_, train_actor,
                                         grad_.head(actor_n), grad_.tail(critic_n));
      if (train_actor && kl_limit > 0.0 && t.approx_kl > kl_limit) {
        stop = true;
        break;
      }
      if (!config_.learn_log_std) {
        grad_.segment(actor_.mean_net().parameter_count(), actor_.log_std().size()).setZero();
      }
      grad_ *= config_.gradient_sign;
      stats.grad_norm += clip_grad_norm(grad_, config_.max_grad_norm);
      if (train_actor) {
        actor_adam_.step(actor_params_, grad_.head(actor_n));
        actor_.set_parameters(actor_params_);
      }
      critic_adam_.step(critic_params_, grad_.tail(critic_n));
      critic_.set_parameters(critic_params_);
      stats.policy_loss += t.policy;
      stats.value_loss += t.value;
      stats.entropy += t.entropy;
      stats.approx_kl += t.approx_kl;
      stats.clip_fraction += t.clip_fraction;
      ++stats.minibatch_steps;
    }
  }
  const auto steps = static_cast<double>(std::max(stats.minibatch_steps, 1L));
  for (double* x : {&stats.policy_loss, &stats.value_loss, &stats.entropy, &stats.approx_kl,
                    &stats.clip_fraction, &stats.grad_norm}) {
    *x /= steps;
  }
  ++iteration_;
  return stats;
}

}  // namespace eco::learn
