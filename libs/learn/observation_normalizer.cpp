#include "learn/observation_normalizer.hpp"

#include <stdexcept>

namespace eco::learn {

ObservationNormalizer::ObservationNormalizer(Eigen::Index size, NormalizerSettings settings)
    : ObservationNormalizer(RunningMoments(size), settings) {}

ObservationNormalizer::ObservationNormalizer(RunningMoments moments, NormalizerSettings settings)
    : moments_(std::move(moments)), settings_(settings) {
  if (!(settings.clip > 0) || !(settings.epsilon > 0)) {
    throw std::invalid_argument("normaliser clip and epsilon must be positive");
  }
  refresh();
}

void ObservationNormalizer::update(const Eigen::Ref<const Eigen::MatrixXf>& raw) {
  moments_.add(raw);
  refresh();
}

void ObservationNormalizer::merge(const RunningMoments& worker) {
  moments_.add(worker);
  refresh();
}

void ObservationNormalizer::refresh() {
  mean_f_ = moments_.mean().cast<float>();
  inv_std_f_ = (moments_.variance().array() + settings_.epsilon).rsqrt().cast<float>().matrix();
  // Before any sample the variance is 0 and 1/sqrt(eps) would blow inputs up: pass them through.
  if (moments_.count() == 0) inv_std_f_.setOnes();
}

void ObservationNormalizer::normalize(const Eigen::Ref<const Eigen::MatrixXf>& raw,
                                      Eigen::Ref<Eigen::MatrixXf> out) const {
  if (raw.rows() != size() || out.rows() != size() || out.cols() != raw.cols()) {
    throw std::invalid_argument("normaliser: observation size differs from the normaliser's");
  }
  const auto clip = static_cast<float>(settings_.clip);
  out = ((raw.colwise() - mean_f_).array().colwise() * inv_std_f_.array())
            .cwiseMax(-clip)
            .cwiseMin(clip)
            .matrix();
}

}  // namespace eco::learn
