#pragma once
// Running mean and variance per feature, in double, updated batch by batch and mergeable across
// workers with the parallel form of Welford's algorithm (Chan et al.): merging the moments of
// two sample sets gives the moments of their union, in any order.
#include <Eigen/Core>
#include <span>
#include <vector>

namespace eco::learn {

class RunningMoments {
 public:
  explicit RunningMoments(Eigen::Index size = 0);
  // Restores a saved state; throws std::invalid_argument if it is inconsistent.
  RunningMoments(double count, Eigen::VectorXd mean, Eigen::VectorXd variance);

  Eigen::Index size() const { return mean_.size(); }
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  // Population variance (divides by count); 0 before any sample.
  Eigen::VectorXd variance() const;

  // Adds the samples in the columns of `batch` (size x N).
  void add(const Eigen::Ref<const Eigen::MatrixXf>& batch);
  void add(const RunningMoments& other);
  // The exact state as [count, mean..., m2...] (m2: the sums of squared deviations), for a
  // checkpoint: restoring from (count, mean, variance) recomputes m2 = variance · count, which
  // can differ from the original in the last bit and so make a resumed run drift from an
  // uninterrupted one. from_flat throws std::invalid_argument on a bad length or value.
  std::vector<double> to_flat() const;
  static RunningMoments from_flat(std::span<const double> flat);

  // One sample, without allocating (Welford's update).
  void add_sample(const Eigen::Ref<const Eigen::VectorXd>& x);

 private:
  double count_ = 0.0;
  Eigen::VectorXd mean_;
  Eigen::VectorXd m2_;  // sum of squared deviations from the mean
};

}  // namespace eco::learn
