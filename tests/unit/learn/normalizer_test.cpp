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

// With a constant reward r and gamma, the discounted returns are r, r(1+g), r(1+g+g^2), ...;
// the scaled reward is r over their running standard deviation.
TEST(RewardScaler, DividesByTheStdOfTheDiscountedReturn) {
  RewardScaler scaler(0.5, 2);
  std::vector<double> returns;
  double ret = 0, last = 0;
  for (int t = 0; t < 6; ++t) {
    ret = 0.5 * ret + 2.0;
    returns.push_back(ret);
    last = scaler.scale(0, 2.0f, false);
  }
  double mean = 0, var = 0;
  for (double r : returns) mean += r / 6;
  for (double r : returns) var += (r - mean) * (r - mean) / 6;
  EXPECT_NEAR(last, 2.0 / std::sqrt(var + 1e-8), 1e-4);
  // An episode end resets that environment's return only.
  scaler.scale(1, 1.0f, true);
  EXPECT_DOUBLE_EQ(scaler.moments().count(), 7.0);
}

}  // namespace
}  // namespace eco::learn
