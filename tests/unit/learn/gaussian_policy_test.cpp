#include "learn/gaussian_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "finite_difference.hpp"

namespace eco::learn {
namespace {

using testing::normal_matrix;
using testing::numeric_gradient;
using testing::relative_error;

GaussianPolicy small_policy(float log_std) {
  GaussianPolicy p({3, 6, 2}, {}, 5, log_std);
  // Non-zero log_std entries that differ, so each one's gradient is checked on its own.
  Eigen::VectorXf flat = p.parameters();
  flat.tail(2) << log_std, log_std - 0.4f;
  p.set_parameters(flat);
  return p;
}

TEST(GaussianPolicy, LogProbAndEntropyMatchTheClosedForm) {
  const GaussianPolicy policy = small_policy(0.3f);
  const Eigen::MatrixXf obs = normal_matrix(3, 5, 1);
  const Eigen::MatrixXf actions = normal_matrix(2, 5, 2);
  GaussianBatch batch;
  policy.log_prob(obs, actions, batch);
  MlpWorkspace ws = policy.mean_net().make_workspace();
  const double log_std[2] = {0.3, -0.1};
  for (int i = 0; i < 5; ++i) {
    const Eigen::VectorXf mu = policy.mean(obs.col(i), ws);
    double expected = 0;
    for (int k = 0; k < 2; ++k) {
      const double sd = std::exp(log_std[k]);
      const double z = (actions(k, i) - mu(k)) / sd;
      expected += -0.5 * z * z - std::log(sd) - 0.5 * std::log(2 * std::numbers::pi);
    }
    EXPECT_NEAR(batch.log_prob(i), expected, 1e-5);
  }
  const double entropy = 0.3 - 0.1 + 2 * 0.5 * (1 + std::log(2 * std::numbers::pi));
  EXPECT_NEAR(policy.entropy(), entropy, 1e-6);
}

// d/dtheta [sum_i c_i log_prob_i + e * entropy] against finite differences over the mean net's
// parameters and log_std together.
TEST(GaussianPolicy, LogProbAndEntropyGradientsMatchFiniteDifferences) {
  const GaussianPolicy policy = small_policy(-0.2f);
  const Eigen::MatrixXf obs = normal_matrix(3, 7, 3);
  const Eigen::MatrixXf actions = normal_matrix(2, 7, 4, 0.5f);
  const Eigen::RowVectorXf c = normal_matrix(1, 7, 5);
  const double e = 0.7;
  const auto objective = [&](const Eigen::VectorXf& flat) {
    GaussianPolicy probe = policy;
    probe.set_parameters(flat);
    GaussianBatch b;
    probe.log_prob(obs, actions, b);
    return b.log_prob.cast<double>().dot(c.cast<double>()) + e * probe.entropy();
  };
  GaussianBatch batch;
  policy.log_prob(obs, actions, batch);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(policy.parameter_count());
  policy.backward(batch, actions, c, e, grad);
  const Eigen::VectorXd numeric = numeric_gradient(objective, policy.parameters());
  EXPECT_LT(relative_error(grad, numeric), 2e-3);
  // The log_std part on its own (two entries, easy to lose in the whole vector's norm).
  EXPECT_LT(relative_error(grad.tail(2), numeric.tail(2)), 2e-3);
}

TEST(GaussianPolicy, SamplesHaveTheDistributionAndTheirLogProb) {
  const GaussianPolicy policy = small_policy(0.5f);  // std e^0.5 and e^0.1
  Eigen::VectorXf obs(3);
  obs << 0.2f, -1.0f, 0.4f;
  MlpWorkspace ws = policy.mean_net().make_workspace();
  const Eigen::VectorXf mu = policy.mean(obs, ws);
  NormalSampler noise(77);
  const int n = 20000;
  Eigen::MatrixXf actions(2, n);
  Eigen::RowVectorXf sampled_log_prob(n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXf a(2);
    float lp = 0;
    policy.sample(obs, ws, noise, a, lp);
    actions.col(i) = a;
    sampled_log_prob(i) = lp;
  }
  const Eigen::VectorXd mean = actions.cast<double>().rowwise().mean();
  const Eigen::VectorXd sd =
      ((actions.cast<double>().colwise() - mean).array().square().rowwise().mean()).sqrt();
  EXPECT_NEAR(mean(0), mu(0), 0.05);
  EXPECT_NEAR(mean(1), mu(1), 0.05);
  EXPECT_NEAR(sd(0), std::exp(0.5), 0.05);
  EXPECT_NEAR(sd(1), std::exp(0.1), 0.05);
  // The log-prob reported at sampling time is the density of the sampled action.
  GaussianBatch batch;
  policy.log_prob(obs.replicate(1, n), actions, batch);
  EXPECT_LT((batch.log_prob - sampled_log_prob).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(GaussianPolicy, SamplingIsSeededAndTheDeterministicActionIsTheMean) {
  const GaussianPolicy policy = small_policy(0.0f);
  const Eigen::VectorXf obs = Eigen::VectorXf::Constant(3, 0.3f);
  MlpWorkspace ws = policy.mean_net().make_workspace();
  NormalSampler a(5), b(5);
  Eigen::VectorXf xa(2), xb(2);
  float la = 0, lb = 0;
  for (int i = 0; i < 10; ++i) {
    policy.sample(obs, ws, a, xa, la);
    policy.sample(obs, ws, b, xb, lb);
    EXPECT_EQ(xa, xb);
  }
  GaussianBatch batch;
  policy.log_prob(obs, Eigen::MatrixXf::Zero(2, 1), batch);
  EXPECT_EQ(policy.mean(obs, ws), batch.mean_acts.output().col(0));
}

TEST(GaussianPolicy, DefaultLogStdIsZero) {
  const GaussianPolicy policy({4, 8, 3}, {}, 1);
  EXPECT_TRUE(policy.log_std().isZero());
  EXPECT_EQ(policy.parameter_count(), policy.mean_net().parameter_count() + 3);
}

}  // namespace
}  // namespace eco::learn
