#include "learn/ppo_loss.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "finite_difference.hpp"

namespace eco::learn {
namespace {

using testing::normal_matrix;
using testing::numeric_gradient;
using testing::relative_error;

struct Fixture {
  PpoConfig config;
  GaussianPolicy actor{{3, 5, 2}, {}, 1, -0.3f};
  Mlp critic{{3, 6, 1}, {}, 2};
  Minibatch mb;

  // Ratios and value steps are placed well inside or well outside their clip intervals, so a
  // finite-difference step never crosses a kink of the objective.
  Fixture() {
    config.clip_range = 0.2;
    config.value_clip_range = 0.5;
    config.value_coef = 0.7;
    config.entropy_coef = 0.05;
    const int m = 16;
    mb.observations = normal_matrix(3, m, 3);
    mb.actions = normal_matrix(2, m, 4, 0.7f);
    mb.advantages = normal_matrix(1, m, 5);
    mb.returns = normal_matrix(1, m, 6);
    GaussianBatch b;
    actor.log_prob(mb.observations, mb.actions, b);
    MlpActivations v;
    critic.forward(mb.observations, v);
    const float ratios[4] = {0.9f, 1.1f, 1.5f, 0.6f};  // in, in, above, below
    const float value_steps[4] = {0.1f, -0.2f, 1.0f, -1.3f};
    mb.old_log_probs.resize(m);
    mb.old_values.resize(m);
    for (int i = 0; i < m; ++i) {
      mb.old_log_probs(i) = b.log_prob(i) - std::log(ratios[i % 4]);
      mb.old_values(i) = v.output()(0, i) - value_steps[(i / 4) % 4];
    }
  }
};

TEST(PpoLoss, TermsMatchTheirDefinitions) {
  Fixture f;
  PpoLoss loss(f.config);
  Eigen::VectorXf ga = Eigen::VectorXf::Zero(f.actor.parameter_count());
  Eigen::VectorXf gc = Eigen::VectorXf::Zero(f.critic.parameter_count());
  const LossTerms t = loss.evaluate(f.actor, f.critic, f.mb, true, ga, gc);
  double policy = 0, kl = 0;
  const double ratios[4] = {0.9, 1.1, 1.5, 0.6};
  for (int i = 0; i < 16; ++i) {
    const double r = ratios[i % 4], a = f.mb.advantages(i);
    policy -= std::min(r * a, std::clamp(r, 0.8, 1.2) * a) / 16;
    kl += (r - 1 - std::log(r)) / 16;
  }
  EXPECT_NEAR(t.policy, policy, 1e-5);
  EXPECT_NEAR(t.approx_kl, kl, 1e-5);
  EXPECT_DOUBLE_EQ(t.clip_fraction, 0.5);
  EXPECT_NEAR(t.entropy, f.actor.entropy(), 1e-12);
  EXPECT_NEAR(t.total, t.policy + 0.7 * t.value - 0.05 * t.entropy, 1e-9);
}

// The full objective (clipped surrogate, clipped value loss, entropy bonus) against finite
// differences over the actor's and the critic's parameters.
TEST(PpoLoss, GradientsMatchFiniteDifferences) {
  Fixture f;
  PpoLoss loss(f.config);
  Eigen::VectorXf ga = Eigen::VectorXf::Zero(f.actor.parameter_count());
  Eigen::VectorXf gc = Eigen::VectorXf::Zero(f.critic.parameter_count());
  loss.evaluate(f.actor, f.critic, f.mb, true, ga, gc);

  const auto total_for_actor = [&](const Eigen::VectorXf& p) {
    GaussianPolicy probe = f.actor;
    probe.set_parameters(p);
    Eigen::VectorXf a = Eigen::VectorXf::Zero(p.size());
    Eigen::VectorXf c = Eigen::VectorXf::Zero(f.critic.parameter_count());
    return PpoLoss(f.config).evaluate(probe, f.critic, f.mb, true, a, c).total;
  };
  const auto total_for_critic = [&](const Eigen::VectorXf& p) {
    Mlp probe = f.critic;
    probe.set_parameters(p);
    Eigen::VectorXf a = Eigen::VectorXf::Zero(f.actor.parameter_count());
    Eigen::VectorXf c = Eigen::VectorXf::Zero(p.size());
    return PpoLoss(f.config).evaluate(f.actor, probe, f.mb, true, a, c).total;
  };
  const Eigen::VectorXd na = numeric_gradient(total_for_actor, f.actor.parameters());
  const Eigen::VectorXd nc = numeric_gradient(total_for_critic, f.critic.parameters());
  EXPECT_GT(na.norm(), 1e-2);
  EXPECT_GT(nc.norm(), 1e-2);
  EXPECT_LT(relative_error(ga, na), 5e-3);
  EXPECT_LT(relative_error(gc, nc), 5e-3);
  // log_std: policy term and entropy bonus both act on it.
  EXPECT_LT(relative_error(ga.tail(2), na.tail(2)), 5e-3);
}

TEST(PpoLoss, FrozenActorGetsNoGradient) {
  Fixture f;
  PpoLoss loss(f.config);
  Eigen::VectorXf ga = Eigen::VectorXf::Zero(f.actor.parameter_count());
  Eigen::VectorXf gc = Eigen::VectorXf::Zero(f.critic.parameter_count());
  loss.evaluate(f.actor, f.critic, f.mb, false, ga, gc);
  EXPECT_TRUE(ga.isZero());
  EXPECT_GT(gc.norm(), 0.0f);
}

}  // namespace
}  // namespace eco::learn
