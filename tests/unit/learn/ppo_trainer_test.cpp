#include "learn/ppo_trainer.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

namespace eco::learn {
namespace {

// Known-answer task: a discounted scalar LQR. State x, action a, next state x' = x + a, reward
// -(x'^2 + r a^2). The optimal policy is linear, a = K x, with K from the Riccati fixed point
//   s = 1 + gamma P,  P = s r / (s + r),  K = -s / (s + r),
// here (r = 0.5, gamma = 0.9) K = -0.726, different both from the greedy one-step gain -2/3 and
// from the dead-beat gain -1, so reaching it shows that discounting and bootstrapping work.
struct Lqr {
  double r = 0.5;
  double gamma = 0.9;
  int horizon = 8;  // episodes are truncated, so returns are bootstrapped from the critic
  // Rewards in units that put values near 1: at 1/10 of that the critic's gradients come close
  // to Adam's eps and it stops fitting the fine curvature the policy depends on. Scaling the
  // reward does not change the optimal policy.
  float reward_scale = 10.0f;

  double optimal_gain() const {
    double p = 0;
    for (int i = 0; i < 1000; ++i) {
      const double s = 1 + gamma * p;
      p = s * r / (s + r);
    }
    const double s = 1 + gamma * p;
    return -s / (s + r);
  }
  // -P of V(x) = -P x^2 under the optimal policy (P = s r / (s + r) at the fixed point).
  double optimal_value_curvature() const {
    const double k = optimal_gain();
    return -((1 + k) * (1 + k) + r * k * k) / (1 - gamma * (1 + k) * (1 + k));
  }
};

PpoConfig lqr_config() {
  PpoConfig c;
  c.gamma = 0.9;
  c.gae_lambda = 0.95;
  c.epochs = 10;
  c.minibatch_count = 4;
  c.actor_hidden = {16};
  c.critic_hidden = {32, 32};
  c.actor_learning_rate = 0.002;
  c.critic_learning_rate = 0.005;
  c.max_grad_norm = 0.5;
  // Without it the action noise collapses early and the clipped ratio then freezes the mean
  // wherever it happens to be; the optimal mean of an LQR does not depend on the noise.
  c.entropy_coef = 0.05;
  c.initial_log_std = -0.5;
  c.critic_warmup_iterations = 3;
  c.seed = 2024;
  return c;
}

RolloutBatch collect(const Lqr& task, const GaussianPolicy& policy, Rng& starts,
                     NormalSampler& noise, int episodes) {
  RolloutBatch batch;
  batch.observation_size = 1;
  batch.action_size = 1;
  MlpWorkspace ws = policy.mean_net().make_workspace();
  Eigen::VectorXf obs(1), action(1);
  for (int e = 0; e < episodes; ++e) {
    obs(0) = static_cast<float>(starts.uniform(-1, 1));
    for (int t = 0; t < task.horizon; ++t) {
      float log_prob = 0;
      policy.sample(obs, ws, noise, action, log_prob);
      const float next = obs(0) + action(0);
      const float reward =
          -task.reward_scale * (next * next + static_cast<float>(task.r) * action(0) * action(0));
      batch.add_step({obs.data(), 1}, {action.data(), 1}, log_prob, reward);
      obs(0) = next;
    }
    batch.end_segment(SegmentEnd::truncated, {obs.data(), 1});
  }
  return batch;
}

// Least-squares slope of the deterministic action over x in [-1, 1], and the largest deviation
// from the optimal linear policy there.
struct Fit {
  double slope;
  double max_error;
};

Fit fit(const GaussianPolicy& policy, double gain) {
  MlpWorkspace ws = policy.mean_net().make_workspace();
  double sxy = 0, sxx = 0, worst = 0;
  for (int i = -10; i <= 10; ++i) {
    Eigen::VectorXf x(1);
    x(0) = 0.1f * static_cast<float>(i);
    const double a = policy.mean(x, ws)(0);
    sxy += x(0) * a;
    sxx += x(0) * x(0);
    worst = std::max(worst, std::abs(a - gain * x(0)));
  }
  return {sxy / sxx, worst};
}

// The x^2 coefficient of the critic's values over x in [-1, 1] (least squares on 1, x^2).
double value_curvature(const Mlp& critic) {
  MlpWorkspace ws = critic.make_workspace();
  Eigen::MatrixXd basis(21, 2);
  Eigen::VectorXd v(21);
  for (int i = -10; i <= 10; ++i) {
    Eigen::VectorXf x(1);
    x(0) = 0.1f * static_cast<float>(i);
    basis.row(i + 10) << 1.0, x(0) * x(0);
    v(i + 10) = critic.forward_one(x, ws)(0);
  }
  return basis.colPivHouseholderQr().solve(v)(1);
}

struct TrainedRun {
  GaussianPolicy actor;
  Mlp critic;
  std::vector<PpoStats> stats;
};

constexpr int kIterations = 300;
constexpr int kEpisodes = 64;

TrainedRun train(PpoConfig config, int iterations) {
  const Lqr task;
  PpoTrainer trainer(config, 1, 1);
  Rng starts(derive_seed(config.seed, "starts"));
  NormalSampler noise(derive_seed(config.seed, "noise"));
  std::vector<PpoStats> stats;
  for (int i = 0; i < iterations; ++i) {
    // Linear decay to 0, the usual PPO schedule: late steps refine instead of jittering.
    const double left = 1.0 - static_cast<double>(i) / iterations;
    trainer.set_learning_rates(config.actor_learning_rate * left,
                               config.critic_learning_rate * left);
    stats.push_back(trainer.update(collect(task, trainer.actor(), starts, noise, kEpisodes)));
  }
  return {trainer.actor(), trainer.critic(), stats};
}

TEST(PpoTrainer, LearnsTheOptimalLqrGainDeterministically) {
  const double gain = Lqr().optimal_gain();
  ASSERT_NEAR(gain, -0.726, 1e-3);
  const TrainedRun a = train(lqr_config(), kIterations);
  const Fit f = fit(a.actor, gain);
  // 0.03 keeps the greedy gain -2/3 (0.06 away) out.
  EXPECT_NEAR(f.slope, gain, 0.03) << "learned slope " << f.slope;
  EXPECT_LT(f.max_error, 0.05);
  // The critic knows the value function: V(x) = -P x^2 + const in reward units.
  const Lqr task;
  EXPECT_NEAR(value_curvature(a.critic) / (task.reward_scale * task.optimal_value_curvature()), 1.0,
              0.08);
  EXPECT_GT(a.stats.back().explained_variance, 0.9);
  // Same seed, same bits.
  const TrainedRun b = train(lqr_config(), kIterations);
  EXPECT_EQ(a.actor.parameters(), b.actor.parameters());
  EXPECT_EQ(a.critic.parameters(), b.critic.parameters());
}

// The same run climbing the loss instead of descending it must not find the optimum: the
// known-answer test above can only pass because the gradients point the right way.
TEST(PpoTrainer, FlippedGradientSignDoesNotLearn) {
  const double gain = Lqr().optimal_gain();
  PpoConfig config = lqr_config();
  config.gradient_sign = -1.0f;
  const TrainedRun run = train(config, kIterations);
  const Fit f = fit(run.actor, gain);
  EXPECT_GT(std::abs(f.slope - gain), 0.3) << "flipped slope " << f.slope;
}

TEST(PpoTrainer, WarmUpTrainsOnlyTheCriticAndStatsAreSane) {
  PpoConfig config = lqr_config();
  config.critic_warmup_iterations = 2;
  PpoTrainer trainer(config, 1, 1);
  Rng starts(1);
  NormalSampler noise(2);
  const Lqr task;
  const Eigen::VectorXf actor_before = trainer.actor().parameters();
  const Eigen::VectorXf critic_before = trainer.critic().parameters();
  for (int i = 0; i < 2; ++i) {
    const PpoStats s = trainer.update(collect(task, trainer.actor(), starts, noise, 8));
    EXPECT_FALSE(s.actor_trained);
    EXPECT_EQ(s.minibatch_steps, config.epochs * config.minibatch_count);
    EXPECT_EQ(s.sample_count, 64u);
    EXPECT_NEAR(s.approx_kl, 0.0, 1e-9);  // the frozen actor still is the sampling policy
    EXPECT_DOUBLE_EQ(s.clip_fraction, 0.0);
  }
  EXPECT_EQ(trainer.actor().parameters(), actor_before);
  EXPECT_NE(trainer.critic().parameters(), critic_before);
  const PpoStats s = trainer.update(collect(task, trainer.actor(), starts, noise, 8));
  EXPECT_TRUE(s.actor_trained);
  EXPECT_NE(trainer.actor().parameters(), actor_before);
  EXPECT_GT(s.approx_kl, 0.0);
  EXPECT_GE(s.clip_fraction, 0.0);
  EXPECT_LE(s.clip_fraction, 1.0);
  EXPECT_EQ(trainer.iteration(), 3);
}

// With learn_log_std false the exploration noise stays where it started and only the mean
// learns; with it true (the default) the same updates move both.
TEST(PpoTrainer, AFixedLogStdLeavesOnlyTheMeanToLearn) {
  const auto run = [](bool learn_log_std) {
    PpoConfig config = lqr_config();
    config.critic_warmup_iterations = 0;
    config.learn_log_std = learn_log_std;
    PpoTrainer trainer(config, 1, 1);
    Rng starts(3);
    NormalSampler noise(4);
    for (int i = 0; i < 3; ++i) trainer.update(collect(Lqr(), trainer.actor(), starts, noise, 8));
    return trainer.actor();
  };
  const GaussianPolicy start = PpoTrainer(lqr_config(), 1, 1).actor();
  const GaussianPolicy fixed = run(false);
  EXPECT_EQ(fixed.log_std(), start.log_std());
  EXPECT_NE(fixed.mean_net().parameters(), start.mean_net().parameters());
  const GaussianPolicy learned = run(true);
  EXPECT_NE(learned.log_std(), start.log_std());
  EXPECT_NE(learned.mean_net().parameters(), start.mean_net().parameters());
}

// With target_kl set, an update ends at the first minibatch whose KL from the sampling policy
// is beyond 1.5 × target_kl, without taking its step; with 0 it runs every epoch.
TEST(PpoTrainer, TargetKlEndsAnUpdateOnceThePolicyMovedTooFar) {
  PpoConfig config = lqr_config();
  config.critic_warmup_iterations = 0;
  const auto run = [&](double target_kl) {
    PpoConfig c = config;
    c.target_kl = target_kl;
    PpoTrainer trainer(c, 1, 1);
    Rng starts(7);
    NormalSampler noise(8);
    const PpoStats s = trainer.update(collect(Lqr(), trainer.actor(), starts, noise, 8));
    return std::pair(s, trainer.actor().parameters());
  };
  const auto [full, full_actor] = run(0.0);
  EXPECT_EQ(full.minibatch_steps, config.epochs * config.minibatch_count);
  const auto [limited, limited_actor] = run(1e-9);
  // The first minibatch sees the sampling policy itself (KL 0) and steps; the next one stops.
  EXPECT_EQ(limited.minibatch_steps, 1);
  EXPECT_NEAR(limited.approx_kl, 0.0, 1e-9);
  EXPECT_NE(limited_actor, full_actor);
  const auto [loose, loose_actor] = run(10.0);
  EXPECT_EQ(loose.minibatch_steps, full.minibatch_steps);
  EXPECT_EQ(loose_actor, full_actor);
}

// The paper's networks from the defaults file: the residual starts at exactly 0 for any input.
TEST(PpoTrainer, DefaultNetworksStartWithAZeroResidual) {
  const PpoConfig config = load_ppo_config(ECO_SOURCE_DIR "/configs/training/ppo-defaults.yaml");
  const PpoTrainer trainer(config, 30, 1);
  EXPECT_EQ(trainer.actor().mean_net().layer_sizes(), (std::vector<int>{30, 128, 128, 128, 1}));
  EXPECT_EQ(trainer.critic().layer_sizes(), (std::vector<int>{30, 128, 128, 128, 1}));
  EXPECT_TRUE(trainer.actor().log_std().isZero());
  MlpActivations acts;
  NormalSampler normal(1);
  Eigen::MatrixXf obs(30, 64);
  for (float& x : obs.reshaped()) x = 5.0f * static_cast<float>(normal.next());
  trainer.actor().mean_net().forward(obs, acts);
  EXPECT_TRUE((acts.output().array() == 0.0f).all());
}

TEST(PpoTrainer, SnapshotCarriesVersionConfigAndWeights) {
  PpoConfig config = lqr_config();
  config.critic_warmup_iterations = 0;
  PpoTrainer trainer(config, 1, 1);
  Rng starts(5);
  NormalSampler noise(6);
  trainer.update(collect(Lqr(), trainer.actor(), starts, noise, 8));
  trainer.update(collect(Lqr(), trainer.actor(), starts, noise, 8));
  const PolicyBundle saved =
      decode_policy(encode_policy(trainer.snapshot("mrtl", ObservationNormalizer(1))), "snapshot");
  EXPECT_EQ(saved.policy_version, 2);
  EXPECT_EQ(saved.actor.parameters(), trainer.actor().parameters());
  ASSERT_TRUE(saved.critic.has_value());
  EXPECT_EQ(saved.critic->parameters(), trainer.critic().parameters());
  const PpoConfig read_back =
      read_ppo_config(config::load_text(saved.training_config, "snapshot").section("ppo"));
  EXPECT_EQ(to_yaml(read_back), to_yaml(config));
}

TEST(PpoTrainer, UsesProvidedValuesAndRefusesMismatchedBatches) {
  PpoConfig config = lqr_config();
  config.minibatch_count = 0;
  config.minibatch_size = 24;  // 64 samples: 24 + 24 + 16
  PpoTrainer trainer(config, 1, 1);
  Rng starts(3);
  NormalSampler noise(4);
  RolloutBatch batch = collect(Lqr(), trainer.actor(), starts, noise, 8);
  const Eigen::RowVectorXf v =
      trainer.values(Eigen::Map<const Eigen::MatrixXf>(batch.observations.data(), 1, 64));
  batch.values.assign(v.data(), v.data() + v.size());
  // Values equal to the critic's own: explained variance is then that of the critic's fit, the
  // same as when the trainer computes them itself.
  PpoTrainer twin(config, 1, 1);
  RolloutBatch without = batch;
  without.values.clear();
  EXPECT_DOUBLE_EQ(trainer.update(batch).explained_variance,
                   twin.update(without).explained_variance);
  EXPECT_EQ(trainer.actor().parameters(), twin.actor().parameters());
  EXPECT_EQ(trainer.update(batch).minibatch_steps, config.epochs * 3);

  RolloutBatch wrong = batch;
  wrong.observation_size = 2;
  wrong.observations.resize(128);
  for (auto& s : wrong.segments) s.final_observation.resize(2);
  EXPECT_THROW(trainer.update(wrong), BatchError);
}

}  // namespace
}  // namespace eco::learn
