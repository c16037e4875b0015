#include "learn/gae.hpp"

#include <gtest/gtest.h>

namespace eco::learn {
namespace {

std::vector<float> ones(const std::vector<float>& steps) {
  return std::vector<float>(steps.size(), 1.0f);
}

// Three steps, gamma 0.5, lambda 1 (Monte Carlo returns minus values), worked out by hand.
TEST(Gae, TerminalSegmentEndsWithZeroAndTruncatedBootstraps) {
  const std::vector<float> rewards = {1, 2, 4};
  const std::vector<float> values = {0.5f, 1, 2};
  const std::vector<Segment> terminal = {{3, SegmentEnd::terminal, {0}}};
  const std::vector<Segment> truncated = {{3, SegmentEnd::truncated, {0}}};
  const std::vector<float> final_value = {8};
  const AdvantageEstimate t =
      estimate_advantages(rewards, ones(rewards), values, terminal, final_value, 0.5, 1);
  // Returns: G2 = 4, G1 = 2 + 0.5*4 = 4, G0 = 1 + 0.5*4 = 3.
  EXPECT_FLOAT_EQ(t.returns[2], 4);
  EXPECT_FLOAT_EQ(t.returns[1], 4);
  EXPECT_FLOAT_EQ(t.returns[0], 3);
  EXPECT_FLOAT_EQ(t.advantages[0], 2.5f);
  const AdvantageEstimate b =
      estimate_advantages(rewards, ones(rewards), values, truncated, final_value, 0.5, 1);
  // Bootstrapped with V(final) = 8: G2 = 4 + 4 = 8, G1 = 2 + 4 = 6, G0 = 1 + 3 = 4.
  EXPECT_FLOAT_EQ(b.returns[2], 8);
  EXPECT_FLOAT_EQ(b.returns[1], 6);
  EXPECT_FLOAT_EQ(b.returns[0], 4);
}

TEST(Gae, LambdaZeroIsTheOneStepTdErrorAndSegmentsDoNotLeak) {
  const std::vector<float> rewards = {1, 1, 1, 1};
  const std::vector<float> values = {1, 2, 3, 4};
  const std::vector<Segment> segments = {{2, SegmentEnd::terminal, {0}},
                                         {2, SegmentEnd::truncated, {0}}};
  const std::vector<float> finals = {100, 10};
  const AdvantageEstimate e =
      estimate_advantages(rewards, ones(rewards), values, segments, finals, 0.9, 0);
  EXPECT_FLOAT_EQ(e.advantages[0], 1 + 0.9f * 2 - 1);
  EXPECT_FLOAT_EQ(e.advantages[1], 1 - 2);  // terminal: the 100 of segment 0 is ignored
  EXPECT_FLOAT_EQ(e.advantages[2], 1 + 0.9f * 4 - 3);
  EXPECT_FLOAT_EQ(e.advantages[3], 1 + 0.9f * 10 - 4);
}

// General lambda against the definition A_t = sum_k (gamma lambda)^k delta_{t+k}.
TEST(Gae, MatchesTheDefinitionAsADiscountedSumOfTdErrors) {
  const std::vector<float> rewards = {0.3f, -1.2f, 0.7f, 2.0f, -0.4f};
  const std::vector<float> values = {0.1f, 0.5f, -0.3f, 1.1f, 0.2f};
  const std::vector<Segment> seg = {{5, SegmentEnd::truncated, {0}}};
  const std::vector<float> finals = {0.9f};
  const double g = 0.97, l = 0.8;
  const AdvantageEstimate e =
      estimate_advantages(rewards, ones(rewards), values, seg, finals, g, l);
  for (int t = 0; t < 5; ++t) {
    double a = 0, w = 1;
    for (int k = t; k < 5; ++k) {
      const double next = k + 1 < 5 ? values[k + 1] : finals[0];
      a += w * (rewards[k] + g * next - values[k]);
      w *= g * l;
    }
    EXPECT_NEAR(e.advantages[t], a, 1e-6);
    EXPECT_NEAR(e.returns[t], a + values[t], 1e-6);
  }
}

// Decisions at environment steps 0 and 3 of a five-step episode, the driver model driving in
// between: with lambda 1 each decision's return is the per-step discounted return from its own
// environment step, and with lambda 0 its TD error reaches across the span by gamma^d.
TEST(Gae, AStepSpanningSeveralEnvironmentStepsIsDiscountedByItsDuration) {
  const double g = 0.9;
  const std::vector<double> env = {1, 2, 3, 4, 5};
  const std::vector<float> rewards = {static_cast<float>(env[0] + g * env[1] + g * g * env[2]),
                                      static_cast<float>(env[3] + g * env[4])};
  const std::vector<float> durations = {3, 2};
  const std::vector<float> values = {0.5f, 1.5f};
  const std::vector<Segment> terminal = {{2, SegmentEnd::terminal, {0}}};
  const std::vector<float> finals = {0};
  const AdvantageEstimate mc =
      estimate_advantages(rewards, durations, values, terminal, finals, g, 1);
  double from3 = env[3] + g * env[4];
  double from0 = env[0] + g * env[1] + g * g * env[2] + g * g * g * from3;
  EXPECT_NEAR(mc.returns[1], from3, 1e-5);
  EXPECT_NEAR(mc.returns[0], from0, 1e-5);

  const std::vector<Segment> truncated = {{2, SegmentEnd::truncated, {0}}};
  const std::vector<float> bootstrap = {10};
  const AdvantageEstimate td =
      estimate_advantages(rewards, durations, values, truncated, bootstrap, g, 0);
  EXPECT_NEAR(td.advantages[0], rewards[0] + g * g * g * values[1] - values[0], 1e-5);
  EXPECT_NEAR(td.advantages[1], rewards[1] + g * g * bootstrap[0] - values[1], 1e-5);
  const std::vector<float> one_short = {3};
  EXPECT_THROW(estimate_advantages(rewards, one_short, values, terminal, finals, g, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace eco::learn
