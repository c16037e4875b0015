#include "training/learner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>

#include "common/files.hpp"
#include "rl/observation.hpp"

namespace eco::training {
namespace {

constexpr const char* kPolicyFile = "policy.eco";
constexpr const char* kOptimizerFile = "optimizer.bin";
// The normaliser's exact moments (the policy file holds variances, which do not restore the
// sums of squares bit for bit): doubles, native byte order, as RunningMoments::to_flat.
constexpr const char* kNormalizerFile = "normalizer.bin";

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

}  // namespace

Learner::Learner(const TrainingConfig& config)
    : config_(config),
      ppo_(config.ppo, rl::kObservationSize, 1),
      normalizer_(rl::kObservationSize, {config.ppo.observation_clip, 1e-8}) {}

learn::PolicyBundle Learner::policy(bool with_critic) const {
  learn::PolicyBundle b = ppo_.snapshot(std::string(rl::to_string(config_.kind)), normalizer_);
  if (!with_critic) b.critic.reset();
  // The run's own file, then the PPO section as used (it may come from a ppo_file).
  b.training_config = config_.text + "\n" + learn::to_yaml(config_.ppo);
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
  const std::vector<double> moments = normalizer_.moments().to_flat();
  write_file_atomically(
      staging / kNormalizerFile,
      std::string(reinterpret_cast<const char*>(moments.data()), moments.size() * sizeof(double)));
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
  ppo_.restore(saved.actor, *saved.critic, read_text_file(dir / kOptimizerFile),
               saved.policy_version);
  const std::string bytes = read_text_file(dir / kNormalizerFile);
  std::vector<double> moments(bytes.size() / sizeof(double));
  if (bytes.size() != (1 + 2 * rl::kObservationSize) * sizeof(double)) {
    throw std::runtime_error((dir / kNormalizerFile).string() + ": " +
                             std::to_string(bytes.size()) + " bytes, expected " +
                             std::to_string((1 + 2 * rl::kObservationSize) * sizeof(double)));
  }
  std::memcpy(moments.data(), bytes.data(), bytes.size());
  try {
    normalizer_ = learn::ObservationNormalizer(learn::RunningMoments::from_flat(moments),
                                               saved.normalizer.settings());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error((dir / kNormalizerFile).string() + ": " + e.what());
  }
}

}  // namespace eco::training
