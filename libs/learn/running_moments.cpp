#include "learn/running_moments.hpp"

#include <stdexcept>

namespace eco::learn {

RunningMoments::RunningMoments(Eigen::Index size)
    : mean_(Eigen::VectorXd::Zero(size)), m2_(Eigen::VectorXd::Zero(size)) {}

RunningMoments::RunningMoments(double count, Eigen::VectorXd mean, Eigen::VectorXd variance)
    : count_(count), mean_(std::move(mean)) {
  if (!(count >= 0) || mean_.size() != variance.size() || !mean_.allFinite() ||
      !variance.allFinite() || (variance.array() < 0).any()) {
    throw std::invalid_argument(
        "running moments need a count >= 0 and finite means and variances >= 0 of equal size");
  }
  m2_ = variance * count;
}

Eigen::VectorXd RunningMoments::variance() const {
  if (count_ <= 0) return Eigen::VectorXd::Zero(mean_.size());
  return m2_ / count_;
}

void RunningMoments::add(const Eigen::Ref<const Eigen::MatrixXf>& batch) {
  if (batch.cols() == 0) return;
  if (batch.rows() != mean_.size()) {
    throw std::invalid_argument("running moments: batch has the wrong feature count");
  }
  const Eigen::MatrixXd x = batch.cast<double>();
  const auto n = static_cast<double>(x.cols());
  const Eigen::VectorXd batch_mean = x.rowwise().mean();
  const Eigen::VectorXd batch_m2 = (x.colwise() - batch_mean).rowwise().squaredNorm();
  RunningMoments other(0);
  other.count_ = n;
  other.mean_ = batch_mean;
  other.m2_ = batch_m2;
  add(other);
}

std::vector<double> RunningMoments::to_flat() const {
  std::vector<double> flat = {count_};
  flat.insert(flat.end(), mean_.begin(), mean_.end());
  flat.insert(flat.end(), m2_.begin(), m2_.end());
  return flat;
}

RunningMoments RunningMoments::from_flat(std::span<const double> flat) {
  if (flat.size() % 2 != 1) {
    throw std::invalid_argument("running moments: a flat state has 1 + 2 x size values");
  }
  const auto n = static_cast<Eigen::Index>(flat.size() / 2);
  RunningMoments m(n);
  m.count_ = flat[0];
  m.mean_ = Eigen::Map<const Eigen::VectorXd>(flat.data() + 1, n);
  m.m2_ = Eigen::Map<const Eigen::VectorXd>(flat.data() + 1 + n, n);
  if (!(m.count_ >= 0) || !m.mean_.allFinite() || !m.m2_.allFinite() || (m.m2_.array() < 0).any()) {
    throw std::invalid_argument(
        "running moments: a flat state needs a count >= 0, finite means and sums of squares >= 0");
  }
  return m;
}

void RunningMoments::add_sample(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != mean_.size()) {
    throw std::invalid_argument("running moments: sample has the wrong feature count");
  }
  count_ += 1.0;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double delta = x(k) - mean_(k);
    mean_(k) += delta / count_;
    m2_(k) += delta * (x(k) - mean_(k));
  }
}

void RunningMoments::add(const RunningMoments& other) {
  if (other.size() != size()) {
    throw std::invalid_argument("running moments of different sizes cannot be merged");
  }
  if (other.count_ == 0) return;
  const double total = count_ + other.count_;
  const Eigen::VectorXd delta = other.mean_ - mean_;
  mean_ += delta * (other.count_ / total);
  m2_ += other.m2_ + delta.cwiseAbs2() * (count_ * other.count_ / total);
  count_ = total;
}

}  // namespace eco::learn
