#include <gtest/gtest.h>

#include <cmath>

#include "learn/normal.hpp"
#include "learn/observation_normalizer.hpp"
#include "learn/reward_scaler.hpp"
#include "learn/running_moments.hpp"

namespace eco::learn {
namespace {

Eigen::MatrixXf samples(int rows, int cols, std::uint64_t seed) {
  NormalSampler normal(seed);
  Eigen::MatrixXf x(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i)
      x(i, j) = static_cast<float>(3.0 * (i + 1) * normal.next() + 5 * i);
  }
  return x;
}

// Mean and population variance of all columns at once, in double: the oracle.
void direct_moments(const Eigen::MatrixXf& x, Eigen::VectorXd& mean, Eigen::VectorXd& var) {
  const Eigen::MatrixXd d = x.cast<double>();
  mean = d.rowwise().mean();
  var = (d.colwise() - mean).array().square().rowwise().mean();
}

TEST(RunningMoments, BatchesAndMergedWorkersAgreeWithTheDirectMoments) {
  const Eigen::MatrixXf all = samples(3, 1000, 1);
  Eigen::VectorXd mean, var;
  direct_moments(all, mean, var);

  RunningMoments batched(3);
  batched.add(all.leftCols(17));
  batched.add(all.middleCols(17, 500));
  batched.add(all.rightCols(483));
  // Three workers that each saw part, merged in another order; one sample at a time for one.
  RunningMoments w1(3), w2(3), w3(3), merged(3);
  w1.add(all.leftCols(400));
  for (int j = 400; j < 401; ++j) w2.add_sample(all.col(j).cast<double>());
  w3.add(all.rightCols(599));
  merged.add(w3);
  merged.add(w1);
  merged.add(w2);
  for (const RunningMoments* m : {&batched, &merged}) {
    EXPECT_DOUBLE_EQ(m->count(), 1000.0);
    EXPECT_TRUE(m->mean().isApprox(mean, 1e-12));
    EXPECT_TRUE(m->variance().isApprox(var, 1e-10));
  }
}

TEST(RunningMoments, SavedStateRestoresAndBadStateIsRefused) {
  RunningMoments m(2);
  m.add(samples(2, 50, 3));
  const RunningMoments restored(m.count(), m.mean(), m.variance());
  RunningMoments more = restored, reference = m;
  more.add(samples(2, 20, 4));
  reference.add(samples(2, 20, 4));
  EXPECT_TRUE(more.mean().isApprox(reference.mean(), 1e-12));
  EXPECT_TRUE(more.variance().isApprox(reference.variance(), 1e-12));
  const RunningMoments sent = RunningMoments::from_flat(m.to_flat());
  EXPECT_EQ(sent.count(), m.count());
  EXPECT_EQ(sent.mean(), m.mean());
  EXPECT_EQ(sent.variance(), m.variance());  // exactly: a resumed run must not drift
  EXPECT_EQ(m.to_flat().size(), 5u);
  RunningMoments resumed = RunningMoments::from_flat(m.to_flat());
  resumed.add(samples(2, 20, 4));
  EXPECT_EQ(resumed.mean(), reference.mean());
  EXPECT_EQ(resumed.variance(), reference.variance());
  EXPECT_THROW(RunningMoments::from_flat(std::vector<double>{1, 2}), std::invalid_argument);
  EXPECT_THROW(RunningMoments::from_flat(std::vector<double>{1, NAN, 1}), std::invalid_argument);
  EXPECT_THROW(RunningMoments(-1, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
  EXPECT_THROW(RunningMoments(1, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, -1)),
               std::invalid_argument);
  EXPECT_THROW(m.add(RunningMoments(3)), std::invalid_argument);  // even when empty
}

TEST(ObservationNormalizer, StandardisesClipsAndPassesThroughBeforeData) {
  ObservationNormalizer norm(2, {4.0, 1e-8});
  Eigen::MatrixXf raw(2, 1);
  raw << 7.0f, -100.0f;
  Eigen::MatrixXf out(2, 1);
  norm.normalize(raw, out);
  EXPECT_FLOAT_EQ(out(0), 4.0f);  // identity, then clip
  EXPECT_FLOAT_EQ(out(1), -4.0f);

  const Eigen::MatrixXf data = samples(2, 5000, 9);
  norm.update(data);
  Eigen::MatrixXf z(2, 5000);
  norm.normalize(data, z);
  const Eigen::VectorXd zm = z.cast<double>().rowwise().mean();
  EXPECT_NEAR(zm(0), 0.0, 1e-3);
  EXPECT_NEAR(zm(1), 0.0, 1e-3);
  // Standardised within the clip: the variance is 1 up to the few clipped tails at 4 sigma.
  const Eigen::VectorXd zv = (z.cast<double>().array().square().rowwise().mean());
  EXPECT_NEAR(zv(0), 1.0, 0.01);
  EXPECT_NEAR(zv(1), 1.0, 0.01);
  EXPECT_LE(z.cwiseAbs().maxCoeff(), 4.0f);
  EXPECT_THROW(norm.normalize(Eigen::MatrixXf::Zero(3, 1), out), std::invalid_argument);
}

// Two segments with gamma 0.5: the first's rewards 2, 2, 2, its middle step spanning two
// environment steps, so its returns are 2, 0.5·2 + 2 = 3 and 0.5²·3 + 2 = 2.75; the second's
// return starts from 0: 1. Each reward is divided by the standard deviation of those four, and
// the moments run on into the next batch.
TEST(RewardScaler, DividesByTheStdOfTheDiscountedReturnsOfEachSegment) {
  RolloutBatch batch;
  batch.observation_size = 1;
  batch.action_size = 1;
  const float obs = 0.0f, action = 0.0f;
  for (const float d : {1.0f, 2.0f, 1.0f}) {
    batch.add_step({&obs, 1}, {&action, 1}, 0.0f, 2.0f);
    batch.durations.back() = d;
  }
  batch.end_segment(SegmentEnd::terminal, {&obs, 1});
  batch.add_step({&obs, 1}, {&action, 1}, 0.0f, 1.0f);
  batch.end_segment(SegmentEnd::truncated, {&obs, 1});

  RewardScaler scaler(0.5);
  RolloutBatch first = batch;
  scaler.scale(first);
  const std::vector<double> returns = {2.0, 3.0, 2.75, 1.0};
  double mean = 0, var = 0;
  for (double r : returns) mean += r / 4;
  for (double r : returns) var += (r - mean) * (r - mean) / 4;
  EXPECT_DOUBLE_EQ(scaler.moments().count(), 4.0);
  EXPECT_NEAR(scaler.moments().mean()(0), mean, 1e-12);
  const double std = std::sqrt(var + 1e-8);
  EXPECT_NEAR(first.rewards[0], 2.0 / std, 1e-5);
  EXPECT_NEAR(first.rewards[3], 1.0 / std, 1e-5);

  RolloutBatch second = batch;
  scaler.scale(second);
  EXPECT_DOUBLE_EQ(scaler.moments().count(), 8.0);
  EXPECT_THROW(scaler.restore(RunningMoments(2)), std::invalid_argument);
}

}  // namespace
}  // namespace eco::learn
