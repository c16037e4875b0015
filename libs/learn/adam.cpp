#include "learn/adam.hpp"

#include <cmath>
#include <stdexcept>

namespace eco::learn {

Adam::Adam(Eigen::Index parameter_count, AdamConfig config)
    : config_(config),
      m_(Eigen::VectorXf::Zero(parameter_count)),
      v_(Eigen::VectorXf::Zero(parameter_count)) {
  if (!(config.learning_rate >= 0) || !(config.eps > 0) || !(config.beta1 >= 0) ||
      !(config.beta1 < 1) || !(config.beta2 >= 0) || !(config.beta2 < 1)) {
    throw std::invalid_argument("Adam: learning rate >= 0, eps > 0 and betas in [0, 1) needed");
  }
}

void Adam::step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grad) {
  if (params.size() != m_.size() || grad.size() != m_.size()) {
    throw std::invalid_argument("Adam: parameter or gradient length differs from the optimiser's");
  }
  ++steps_;
  const auto b1 = static_cast<float>(config_.beta1);
  const auto b2 = static_cast<float>(config_.beta2);
  m_ = b1 * m_ + (1.0f - b1) * grad;
  v_ = b2 * v_ + (1.0f - b2) * grad.cwiseAbs2();
  // Bias corrections in double: beta^t underflows float precision long before it matters.
  const double c1 = 1.0 - std::pow(config_.beta1, static_cast<double>(steps_));
  const double c2 = 1.0 - std::pow(config_.beta2, static_cast<double>(steps_));
  const auto step_size = static_cast<float>(config_.learning_rate / c1);
  const auto sqrt_c2 = static_cast<float>(std::sqrt(c2));
  const auto eps = static_cast<float>(config_.eps);
  params.array() -= step_size * m_.array() / (v_.array().sqrt() / sqrt_c2 + eps);
}

void Adam::restore(Eigen::VectorXf first, Eigen::VectorXf second, long steps) {
  if (first.size() != m_.size() || second.size() != v_.size() || steps < 0 || !first.allFinite() ||
      !second.allFinite() || (second.array() < 0).any()) {
    throw std::invalid_argument("Adam: restored moments do not fit this optimiser");
  }
  m_ = std::move(first);
  v_ = std::move(second);
  steps_ = steps;
}

double clip_grad_norm(Eigen::Ref<Eigen::VectorXf> grad, double max_norm) {
  const double norm = grad.cast<double>().norm();
  if (norm > max_norm && norm > 0) grad *= static_cast<float>(max_norm / norm);
  return norm;
}

}  // namespace eco::learn
