#include "learn/rollout_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace eco::learn {
namespace {

// Two segments: 2 steps ending terminal, 1 step truncated; obs 3, action 2.
RolloutBatch example(bool with_values) {
  RolloutBatch b;
  b.observation_size = 3;
  b.action_size = 2;
  const float obs[3][3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  const float act[3][2] = {{0.1f, 0.2f}, {0.3f, 0.4f}, {0.5f, 0.6f}};
  for (int i = 0; i < 3; ++i) {
    if (with_values) {
      b.add_step(obs[i], act[i], -1.0f - i, 0.5f * i, 10.0f + i);
    } else {
      b.add_step(obs[i], act[i], -1.0f - i, 0.5f * i);
    }
    if (i == 1) {
      b.durations.back() = 3;  // the driver model drove on for two more environment steps
      b.end_segment(SegmentEnd::terminal, std::vector<float>{0, 0, 0});
    }
  }
  b.end_segment(SegmentEnd::truncated, std::vector<float>{-1, -2, -3});
  return b;
}

void expect_same(const RolloutBatch& a, const RolloutBatch& b) {
  EXPECT_EQ(a.observation_size, b.observation_size);
  EXPECT_EQ(a.action_size, b.action_size);
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.log_probs, b.log_probs);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.durations, b.durations);
  EXPECT_EQ(a.values, b.values);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].step_count, b.segments[i].step_count);
    EXPECT_EQ(a.segments[i].end, b.segments[i].end);
    EXPECT_EQ(a.segments[i].final_observation, b.segments[i].final_observation);
  }
}

TEST(RolloutBatch, BuildsSegmentsAndRoundTripsThroughFloats) {
  for (bool with_values : {false, true}) {
    const RolloutBatch b = example(with_values);
    ASSERT_EQ(b.segments.size(), 2u);
    EXPECT_EQ(b.segments[0].step_count, 2u);
    EXPECT_EQ(b.segments[1].step_count, 1u);
    EXPECT_EQ(b.durations, (std::vector<float>{1, 3, 1}));
    const std::vector<float> flat = serialize(b);
    EXPECT_EQ(flat.size(), 7 + 3 * 3 + 3 * 2 + 3 + 3 + 3 + (with_values ? 3 : 0) + 2 * (2 + 3));
    expect_same(deserialize(flat), b);
  }
}

TEST(RolloutBatch, AppendConcatenatesWorkers) {
  RolloutBatch a = example(true);
  a.append(example(true));
  EXPECT_EQ(a.step_count(), 6u);
  EXPECT_EQ(a.segments.size(), 4u);
  EXPECT_NO_THROW(validate(a));
  EXPECT_THROW(a.append(example(false)), BatchError);
}

TEST(RolloutBatch, DeserializeRefusesDamagedBuffers) {
  const std::vector<float> good = serialize(example(true));
  const auto refuses = [](std::vector<float> buffer, const std::string& expected) {
    try {
      deserialize(buffer);
      ADD_FAILURE() << "accepted a buffer that should fail with: " << expected;
    } catch (const BatchError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refuses({good.begin(), good.end() - 1}, "truncated");
  refuses({good.begin(), good.begin() + 3}, "truncated");
  std::vector<float> longer = good;
  longer.push_back(0);
  refuses(longer, "trailing");
  std::vector<float> bad = good;
  bad[0] = 1;
  refuses(bad, "magic");
  bad = good;
  bad[1] = 1;  // before durations
  refuses(bad, "version");
  bad = good;
  bad[4] = 2.5f;  // step count not whole
  refuses(bad, "step count");
  bad = good;
  bad[7 + 4] = std::numeric_limits<float>::quiet_NaN();  // an observation
  refuses(bad, "observations are not finite");
  bad = good;
  bad[7 + 9 + 6 + 3 + 1] = std::numeric_limits<float>::infinity();  // a reward
  refuses(bad, "rewards are not finite");
  bad = good;
  bad[7 + 9 + 6 + 3 + 3 + 1] = 0.5f;  // a duration
  refuses(bad, "step 1 spans");
  bad = good;
  bad[7 + 9 + 6 + 12] = 3;  // the first segment claims 3 steps
  refuses(bad, "segments cover 4 of 3 steps");
  bad = good;
  bad[7 + 9 + 6 + 12 + 1] = 2;  // end flag
  refuses(bad, "end flag");
}

TEST(RolloutBatch, ValidateNamesTheInconsistency) {
  RolloutBatch b = example(false);
  b.actions.pop_back();
  EXPECT_THROW(validate(b), BatchError);
  b = example(false);
  b.segments.pop_back();
  try {
    validate(b);
    ADD_FAILURE();
  } catch (const BatchError& e) {
    EXPECT_NE(std::string(e.what()).find("segments cover 2 of 3"), std::string::npos);
  }
  b = example(false);
  b.segments[1].final_observation.pop_back();
  EXPECT_THROW(serialize(b), BatchError);
}

}  // namespace
}  // namespace eco::learn
