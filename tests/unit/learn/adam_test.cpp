#include "learn/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace eco::learn {
namespace {

// With bias correction the first step is lr * g / (|g| + eps): about lr in the gradient's sign,
// whatever the gradient's scale.
TEST(Adam, FirstStepIsTheLearningRateAgainstTheGradient) {
  Adam adam(3, {0.01, 0.9, 0.999, 1e-5});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(3);
  Eigen::VectorXf g(3);
  g << 100.0f, -0.5f, 0.0f;
  adam.step(p, g);
  EXPECT_NEAR(p(0), -0.01 * 100 / (100 + 1e-5), 1e-7);
  EXPECT_NEAR(p(1), 0.01 * 0.5 / (0.5 + 1e-5), 1e-7);
  EXPECT_EQ(p(2), 0.0f);
  EXPECT_EQ(adam.step_count(), 1);
}

// Second step computed by hand from the moment recursions.
TEST(Adam, SecondStepFollowsTheMomentRecursions) {
  const double lr = 0.1, b1 = 0.9, b2 = 0.999, eps = 1e-5;
  Adam adam(1, {lr, b1, b2, eps});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(1);
  adam.step(p, Eigen::VectorXf::Constant(1, 2.0f));
  const float after_first = p(0);
  adam.step(p, Eigen::VectorXf::Constant(1, -1.0f));
  const double m = b1 * (1 - b1) * 2.0 + (1 - b1) * -1.0;
  const double v = b2 * (1 - b2) * 4.0 + (1 - b2) * 1.0;
  const double m_hat = m / (1 - b1 * b1), v_hat = v / (1 - b2 * b2);
  EXPECT_NEAR(p(0) - after_first, -lr * m_hat / (std::sqrt(v_hat) + eps), 1e-6);
}

TEST(Adam, MinimisesAnIllConditionedQuadratic) {
  Adam adam(2, {0.05, 0.9, 0.999, 1e-8});
  Eigen::VectorXf p(2);
  p << 3.0f, -2.0f;
  for (int i = 0; i < 2000; ++i) {
    Eigen::VectorXf g(2);
    g << 2.0f * 100.0f * (p(0) - 1.0f), 2.0f * 0.01f * (p(1) + 1.0f);  // 100 (x-1)^2 + 0.01 (y+1)^2
    adam.step(p, g);
  }
  EXPECT_NEAR(p(0), 1.0f, 1e-2f);
  EXPECT_NEAR(p(1), -1.0f, 1e-2f);
}

TEST(Adam, RefusesMismatchedLengthsAndBadSettings) {
  Adam adam(2, {});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(2);
  EXPECT_THROW(adam.step(p, Eigen::VectorXf::Zero(3)), std::invalid_argument);
  EXPECT_THROW(Adam(2, {0.1, 0.9, 0.999, 0.0}), std::invalid_argument);
  EXPECT_THROW(Adam(2, {0.1, 1.0, 0.999, 1e-5}), std::invalid_argument);
}

TEST(ClipGradNorm, ScalesDownOnlyAboveTheLimit) {
  Eigen::VectorXf g(2);
  g << 3.0f, 4.0f;
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, 10.0), 5.0);
  EXPECT_FLOAT_EQ(g(0), 3.0f);
  EXPECT_NEAR(clip_grad_norm(g, 0.5), 5.0, 1e-6);
  EXPECT_NEAR(g.norm(), 0.5f, 1e-6f);
  EXPECT_NEAR(g(0) / g(1), 0.75f, 1e-6f);  // direction kept
  Eigen::VectorXf zero = Eigen::VectorXf::Zero(3);
  EXPECT_EQ(clip_grad_norm(zero, 0.5), 0.0);
  EXPECT_TRUE(zero.isZero());
}

}  // namespace
}  // namespace eco::learn
