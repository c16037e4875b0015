#pragma once
// Observation normalisation as PPO implementations do it: subtract the running mean, divide by
// the running standard deviation and clip. Workers each accumulate moments of what they saw; the
// trainer merges them, and the merged state travels with the policy so deployment normalises
// exactly as training did.
#include <Eigen/Core>

#include "learn/running_moments.hpp"

namespace eco::learn {

struct NormalizerSettings {
  double clip = 10.0;     // normalised values are clipped to [-clip, clip]
  double epsilon = 1e-8;  // added to the variance so constant features stay finite
};

class ObservationNormalizer {
 public:
  explicit ObservationNormalizer(Eigen::Index size = 0, NormalizerSettings settings = {});
  ObservationNormalizer(RunningMoments moments, NormalizerSettings settings);

  Eigen::Index size() const { return moments_.size(); }
  const RunningMoments& moments() const { return moments_; }
  const NormalizerSettings& settings() const { return settings_; }

  void update(const Eigen::Ref<const Eigen::MatrixXf>& raw);
  void merge(const RunningMoments& worker);

  // `out` = clip((raw - mean) / sqrt(var + eps)) per column; allocation-free. Before the first
  // sample it only clips.
  void normalize(const Eigen::Ref<const Eigen::MatrixXf>& raw,
                 Eigen::Ref<Eigen::MatrixXf> out) const;

 private:
  // Float copies of mean and 1/std, so normalising a sample is a few vector operations.
  void refresh();

  RunningMoments moments_;
  NormalizerSettings settings_;
  Eigen::VectorXf mean_f_;
  Eigen::VectorXf inv_std_f_;
};

}  // namespace eco::learn
