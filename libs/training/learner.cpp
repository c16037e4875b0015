#include "training/learner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>

#include "common/files.hpp"
#include "control/nominal_config.hpp"
#include "rl/observation.hpp"

namespace eco::training {
namespace {

constexpr const char* kPolicyFile = "policy.eco";
constexpr const char* kOptimizerFile = "optimizer.bin";
// The normaliser's exact moments (the policy file holds variances, which do not restore the
// sums of squares bit for bit): doubles, native byte order, as RunningMoments::to_flat.
constexpr const char* kNormalizerFile = "normalizer.bin";
// The reward scaler's moments of the discounted return, in the same form.
constexpr const char* kRewardMomentsFile = "reward_moments.bin";

void write_moments(const std::filesystem::path& file, const learn::RunningMoments& moments) {
  const std::vector<double> flat = moments.to_flat();
  write_file_atomically(
      file, std::string(reinterpret_cast<const char*>(flat.data()), flat.size() * sizeof(double)));
}

learn::RunningMoments read_moments(const std::filesystem::path& file, Eigen::Index size) {
  const std::string bytes = read_text_file(file);
  const std::size_t expected = (1 + 2 * static_cast<std::size_t>(size)) * sizeof(double);
  if (bytes.size() != expected) {
    throw std::runtime_error(file.string() + ": " + std::to_string(bytes.size()) +
                             " bytes, expected " + std::to_string(expected));
  }
  std::vector<double> flat(bytes.size() / sizeof(double));
  std::memcpy(flat.data(), bytes.data(), bytes.size());
  try {
    return learn::RunningMoments::from_flat(flat);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

// Normalises a batch's raw observations in place with the normaliser its actions were sampled
// under, so the log-probabilities in the batch stay those of the same inputs.
void normalise(learn::RolloutBatch& batch, const learn::ObservationNormalizer& normalizer) {
  const auto obs = static_cast<Eigen::Index>(batch.observation_size);
  Eigen::Map<Eigen::MatrixXf> steps(batch.observations.data(), obs,
                                    static_cast<Eigen::Index>(batch.step_count()));
  const Eigen::MatrixXf raw = steps;
  normalizer.normalize(raw, steps);
  for (auto& s : batch.segments) {
    Eigen::Map<Eigen::VectorXf> final_obs(s.final_observation.data(), obs);
    const Eigen::VectorXf raw_final = final_obs;
    normalizer.normalize(raw_final, final_obs);
  }
}

learn::NormalizerSettings normalizer_settings(const TrainingConfig& config) {
  return {config.ppo.observation_clip, 1e-8};
}

// `what` ("FILE: the checkpoint") begins the message.
void check_nominal(const learn::PolicyBundle& saved, const TrainingConfig& config,
                   const std::string& what) {
  if (const std::string differs = control::nominal_differences(
          saved.nominal, control::describe_nominal(config.evaluation.nominal));
      !saved.nominal.empty() && !differs.empty()) {
    throw std::runtime_error(what + " was trained on another nominal controller (" + differs + ")");
  }
}

// The policy a run fine-tunes, checked against what the run trains: the same method (a residual
// and a policy from scratch mean different actions), the networks of its ppo: section, and the
// nominal controller the residual was learned on.
std::optional<learn::PolicyBundle> initial_policy(const TrainingConfig& config) {
  if (config.initial_policy.empty()) return std::nullopt;
  const std::string name = "initial_policy " + config.initial_policy.string();
  learn::PolicyBundle p = [&] {
    try {
      return learn::load_policy_file(config.initial_policy);
    } catch (const learn::PolicyFileError& e) {
      throw std::runtime_error("initial_policy: " + std::string(e.what()));
    }
  }();
  if (p.kind != rl::to_string(config.kind)) {
    throw std::runtime_error(name + ": a " + p.kind + " policy, the config trains " +
                             std::string(rl::to_string(config.kind)));
  }
  const auto shape = [](const std::vector<int>& sizes) {
    std::string s;
    for (const int n : sizes) s += (s.empty() ? "" : "x") + std::to_string(n);
    return s;
  };
  const std::vector<int> actor =
      learn::network_layers(rl::kObservationSize, config.ppo.actor_hidden, 1);
  if (p.actor.mean_net().layer_sizes() != actor) {
    throw std::runtime_error(name + ": actor " + shape(p.actor.mean_net().layer_sizes()) +
                             ", ppo.actor_hidden makes " + shape(actor));
  }
  const std::vector<int> critic =
      learn::network_layers(rl::kObservationSize, config.ppo.critic_hidden, 1);
  if (p.critic && p.critic->layer_sizes() != critic) {
    throw std::runtime_error(name + ": critic " + shape(p.critic->layer_sizes()) +
                             ", ppo.critic_hidden makes " + shape(critic));
  }
  if (p.normalizer.moments().count() > 0 && !config.ppo.normalize_observations) {
    throw std::runtime_error(name +
                             ": it normalises observations, and ppo.normalize_observations "
                             "is false");
  }
  check_nominal(p, config, name);
  return p;
}

}  // namespace

Learner::Learner(const TrainingConfig& config) : Learner(config, initial_policy(config)) {}

Learner::Learner(const TrainingConfig& config, std::optional<learn::PolicyBundle> initial)
    : config_(config),
      ppo_(initial ? learn::PpoTrainer(config.ppo, std::move(initial->actor),
                                       initial->critic
                                           ? std::move(*initial->critic)
                                           : learn::make_critic(config.ppo, rl::kObservationSize))
                   : learn::PpoTrainer(config.ppo, rl::kObservationSize, 1)),
      normalizer_(initial ? learn::ObservationNormalizer(initial->normalizer.moments(),
                                                         normalizer_settings(config))
                          : learn::ObservationNormalizer(rl::kObservationSize,
                                                         normalizer_settings(config))),
      reward_scaler_(config.ppo.gamma) {}

learn::PolicyBundle Learner::policy(bool with_critic) const {
  learn::PolicyBundle b = ppo_.snapshot(std::string(rl::to_string(config_.kind)), normalizer_);
  if (!with_critic) b.critic.reset();
  // The run's own file, then the PPO section as used (it may come from a ppo_file).
  b.training_config = config_.text + "\n" + learn::to_yaml(config_.ppo);
  b.nominal = control::describe_nominal(config_.evaluation.nominal);
  return b;
}

IterationReport Learner::update(const std::vector<TaskResult>& results, double rollout_wall_s) {
  IterationReport report;
  report.iteration = version();
  report.rollout_wall_s = rollout_wall_s;
  learn::RolloutBatch batch;
  batch.observation_size = rl::kObservationSize;
  batch.action_size = 1;
  int with_trips = 0;
  for (const auto& r : results) {
    batch.append(r.batch);
    if (!std::isnan(r.summary.co2_g_per_vehicle) && !std::isnan(r.summary.mean_speed_m_s)) {
      report.co2_g_per_veh += r.summary.co2_g_per_vehicle;
      report.mean_speed_m_s += r.summary.mean_speed_m_s;
      ++with_trips;
    }
    report.throughput_veh_h += r.summary.throughput_veh_h / static_cast<double>(results.size());
    report.env_steps += r.summary.env_steps;
    report.decisions += r.summary.decisions;
  }
  // Trip means over the episodes in which any counted trip finished.
  report.co2_g_per_veh = with_trips > 0 ? report.co2_g_per_veh / with_trips : std::nan("");
  report.mean_speed_m_s = with_trips > 0 ? report.mean_speed_m_s / with_trips : std::nan("");
  double reward_sum = 0.0;
  for (const float r : batch.rewards) reward_sum += r;
  report.segments = batch.segments.size();
  report.mean_return = batch.segments.empty() ? 0.0 : reward_sum / batch.segments.size();

  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXf raw =
      Eigen::Map<const Eigen::MatrixXf>(batch.observations.data(), batch.observation_size,
                                        static_cast<Eigen::Index>(batch.step_count()));
  if (config_.ppo.normalize_observations) normalise(batch, normalizer_);
  for (float& r : batch.rewards) r = static_cast<float>(r * config_.reward_scale);
  if (config_.ppo.scale_rewards) reward_scaler_.scale(batch);
  const learn::LearningRates rates =
      learn::learning_rates_at(config_.ppo, report.iteration, config_.iterations);
  ppo_.set_learning_rates(rates.actor, rates.critic);
  report.ppo = ppo_.update(batch);
  // The next version normalises with what this iteration saw as well.
  if (config_.ppo.normalize_observations && raw.cols() > 0) normalizer_.update(raw);
  report.update_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void Learner::save_checkpoint(const std::filesystem::path& dir) const {
  const std::filesystem::path staging = staging_path(dir);
  std::filesystem::remove_all(staging);
  std::filesystem::create_directories(staging);
  learn::save_policy_file(staging / kPolicyFile, policy(true));
  write_file_atomically(staging / kOptimizerFile, ppo_.optimizer_state());
  write_moments(staging / kNormalizerFile, normalizer_.moments());
  write_moments(staging / kRewardMomentsFile, reward_scaler_.moments());
  std::filesystem::remove_all(dir);
  std::filesystem::rename(staging, dir);
}

void Learner::load_checkpoint(const std::filesystem::path& dir) {
  learn::PolicyBundle saved = learn::load_policy_file(dir / kPolicyFile);
  if (saved.kind != rl::to_string(config_.kind)) {
    throw std::runtime_error(dir.string() + ": a " + saved.kind +
                             " checkpoint, the config trains " +
                             std::string(rl::to_string(config_.kind)));
  }
  if (!saved.critic) throw std::runtime_error(dir.string() + ": checkpoint without a critic");
  check_nominal(saved, config_, dir.string() + ": the checkpoint");
  ppo_.restore(saved.actor, *saved.critic, read_text_file(dir / kOptimizerFile),
               saved.policy_version);
  const std::filesystem::path normalizer_file = dir / kNormalizerFile;
  try {
    normalizer_ = learn::ObservationNormalizer(read_moments(normalizer_file, rl::kObservationSize),
                                               saved.normalizer.settings());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(normalizer_file.string() + ": " + e.what());
  }
  // A checkpoint without reward moments cannot resume a run that scales rewards exactly.
  const std::filesystem::path reward_file = dir / kRewardMomentsFile;
  if (std::filesystem::exists(reward_file)) {
    reward_scaler_.restore(read_moments(reward_file, 1));
  } else if (config_.ppo.scale_rewards) {
    throw std::runtime_error(reward_file.string() +
                             ": missing, and this run scales rewards (ppo.scale_rewards)");
  }
}

}  // namespace eco::training
