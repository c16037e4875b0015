#include "learn/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "finite_difference.hpp"
#include "learn/normal.hpp"

namespace eco::learn {
namespace {

using testing::numeric_gradient;
using testing::relative_error;

Eigen::MatrixXf inputs(int rows, int cols, std::uint64_t seed) {
  NormalSampler normal(seed);
  Eigen::MatrixXf x(rows, cols);
  for (float& v : x.reshaped()) v = static_cast<float>(normal.next());
  return x;
}

// The network written out by hand for 2 -> 2 (tanh) -> 1 with chosen weights.
TEST(Mlp, ForwardMatchesTheFormulaAndTheFlatLayout) {
  Mlp net({2, 2, 1}, {}, 1);
  ASSERT_EQ(net.parameter_count(), 2 * 2 + 2 + 1 * 2 + 1);
  Eigen::VectorXf p(9);
  // W1 column-major [[0.1, 0.3], [0.2, 0.4]], b1 = [0.5, -0.5], W2 = [0.7, -0.9], b2 = 0.25.
  p << 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, -0.5f, 0.7f, -0.9f, 0.25f;
  net.set_parameters(p);
  Eigen::MatrixXf x(2, 2);
  x << 1.0f, -2.0f, 0.5f, 3.0f;  // two samples: (1, 0.5) and (-2, 3)
  MlpActivations acts;
  net.forward(x, acts);
  for (int s = 0; s < 2; ++s) {
    const double x0 = x(0, s), x1 = x(1, s);
    const double h0 = std::tanh(0.1 * x0 + 0.3 * x1 + 0.5);
    const double h1 = std::tanh(0.2 * x0 + 0.4 * x1 - 0.5);
    EXPECT_NEAR(acts.output()(0, s), 0.7 * h0 - 0.9 * h1 + 0.25, 1e-6) << "sample " << s;
  }
}

TEST(Mlp, GradientsMatchFiniteDifferences) {
  const Mlp net({3, 5, 4, 2}, {}, 7);
  const Eigen::MatrixXf x = inputs(3, 6, 11);
  // Loss = sum of outputs weighted by fixed coefficients, so every output matters differently.
  const Eigen::MatrixXf w = inputs(2, 6, 12);
  const auto loss = [&](const Eigen::VectorXf& params) {
    Mlp probe = net;
    probe.set_parameters(params);
    MlpActivations acts;
    probe.forward(x, acts);
    return (acts.output().cast<double>().array() * w.cast<double>().array()).sum();
  };
  MlpActivations acts;
  net.forward(x, acts);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(net.parameter_count());
  Eigen::MatrixXf input_grad;
  net.backward(acts, w, grad, &input_grad);
  const Eigen::VectorXd numeric = numeric_gradient(loss, net.parameters());
  EXPECT_LT(relative_error(grad, numeric), 2e-3);

  // Input gradient, one sample column at a time.
  const auto loss_of_input = [&](const Eigen::VectorXf& flat_x) {
    MlpActivations a;
    net.forward(flat_x.reshaped(3, 6), a);
    return (a.output().cast<double>().array() * w.cast<double>().array()).sum();
  };
  const Eigen::VectorXf x_flat = x.reshaped();
  EXPECT_LT(relative_error(input_grad.reshaped(), numeric_gradient(loss_of_input, x_flat)), 2e-3);
}

TEST(Mlp, BackwardAccumulatesIntoTheGradient) {
  const Mlp net({2, 3, 1}, {}, 3);
  const Eigen::MatrixXf x = inputs(2, 4, 5);
  MlpActivations acts;
  net.forward(x, acts);
  const Eigen::MatrixXf ones = Eigen::MatrixXf::Ones(1, 4);
  Eigen::VectorXf once = Eigen::VectorXf::Zero(net.parameter_count());
  net.backward(acts, ones, once);
  Eigen::VectorXf twice = once;
  net.backward(acts, ones, twice);
  EXPECT_TRUE(twice.isApprox(2 * once));
}

TEST(Mlp, InitialisationIsSeededAndOrthogonal) {
  MlpInit init;
  init.hidden_gain = 2.0f;
  const Mlp a({30, 128, 128, 1}, init, 42);
  const Mlp b({30, 128, 128, 1}, init, 42);
  const Mlp c({30, 128, 128, 1}, init, 43);
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_NE(a.parameters(), c.parameters());
  // First layer 128 x 30: orthonormal columns times the gain, so W^T W = gain^2 I.
  const Eigen::Map<const Eigen::MatrixXf> w1(a.parameters().data(), 128, 30);
  EXPECT_TRUE((w1.transpose() * w1).isApprox(4.0f * Eigen::MatrixXf::Identity(30, 30), 1e-4f));
  // Second layer 128 x 128: orthogonal.
  const Eigen::Map<const Eigen::MatrixXf> w2(a.parameters().data() + 128 * 31, 128, 128);
  EXPECT_TRUE((w2 * w2.transpose()).isApprox(4.0f * Eigen::MatrixXf::Identity(128, 128), 1e-4f));
  // Biases start at 0.
  EXPECT_TRUE(a.parameters().segment(128 * 30, 128).isZero());
}

TEST(Mlp, ScaledInitialisationHasTheRequestedSpread) {
  MlpInit init;
  init.scheme = InitScheme::scaled;
  init.hidden_gain = 1.0f;
  const Mlp net({400, 300, 1}, init, 9);
  const Eigen::Map<const Eigen::MatrixXf> w(net.parameters().data(), 300, 400);
  const double std = std::sqrt(w.cast<double>().array().square().mean());
  EXPECT_NEAR(std, 1.0 / std::sqrt(400.0), 0.002);
}

TEST(Mlp, ZeroOutputLayerGivesExactlyZero) {
  MlpInit init;
  init.zero_output_layer = true;
  const Mlp net({5, 16, 16, 2}, init, 1);
  MlpActivations acts;
  net.forward(inputs(5, 10, 2) * 100.0f, acts);
  EXPECT_TRUE((acts.output().array() == 0.0f).all());
  // Hidden layers are still initialised, so the zero comes from the last layer alone and the
  // gradient w.r.t. the last layer's weights is not zero.
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(net.parameter_count());
  net.backward(acts, Eigen::MatrixXf::Ones(2, 10), grad);
  EXPECT_GT(grad.tail(2 * 17).norm(), 0.1f);
}

TEST(Mlp, SingleSampleInferenceMatchesTheBatchAndDoesNotAllocate) {
  const Mlp net({30, 128, 128, 128, 1}, {}, 4);
  const Eigen::MatrixXf x = inputs(30, 8, 3);
  MlpActivations acts;
  net.forward(x, acts);
  MlpWorkspace ws = net.make_workspace();
  if (testing::allocation_counting_available()) {
    // The counter sees Eigen's allocations, so a silent zero below means something.
    const std::size_t before = testing::allocation_count();
    const Eigen::VectorXf scratch = x.col(0) * 2.0f;
    EXPECT_GT(testing::allocation_count(), before) << scratch(0);
  }
  for (int s = 0; s < 8; ++s) {
    const Eigen::VectorXf sample = x.col(s);
    const std::size_t before = testing::allocation_count();
    const Eigen::VectorXf& y = net.forward_one(sample, ws);
    const std::size_t after = testing::allocation_count();
    if (testing::allocation_counting_available()) {
      EXPECT_EQ(after, before) << "forward_one allocated";
    }
    EXPECT_NEAR(y(0), acts.output()(0, s), 1e-5f);
  }
}

TEST(Mlp, ParametersRoundTripAndBadOnesAreRefused) {
  Mlp a({3, 4, 2}, {}, 1);
  const Mlp b({3, 4, 2}, {}, 2);
  a.set_parameters(b.parameters());
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_THROW(a.set_parameters(Eigen::VectorXf::Zero(5)), std::invalid_argument);
  Eigen::VectorXf bad = b.parameters();
  bad(3) = std::nanf("");
  EXPECT_THROW(a.set_parameters(bad), std::invalid_argument);
  EXPECT_EQ(a.parameters(), b.parameters());  // unchanged after a refusal
  EXPECT_THROW(Mlp({3}, {}, 1), std::invalid_argument);
  EXPECT_THROW(Mlp({3, 0, 1}, {}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace eco::learn
