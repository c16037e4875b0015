#include "learn/gaussian_policy.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace eco::learn {
namespace {

const float kHalfLog2Pi = static_cast<float>(0.5 * std::log(2.0 * std::numbers::pi));

}  // namespace

GaussianPolicy::GaussianPolicy(std::vector<int> layer_sizes, const MlpInit& init,
                               std::uint64_t seed, float initial_log_std)
    : mean_net_(std::move(layer_sizes), init, seed),
      log_std_(Eigen::VectorXf::Constant(mean_net_.output_size(), initial_log_std)) {}

GaussianPolicy::GaussianPolicy(Mlp mean_net, Eigen::VectorXf log_std)
    : mean_net_(std::move(mean_net)), log_std_(std::move(log_std)) {
  if (log_std_.size() != mean_net_.output_size() || !log_std_.allFinite()) {
    throw std::invalid_argument("log_std must be finite with one entry per action");
  }
}

Eigen::VectorXf GaussianPolicy::parameters() const {
  Eigen::VectorXf flat(parameter_count());
  flat << mean_net_.parameters(), log_std_;
  return flat;
}

void GaussianPolicy::set_parameters(const Eigen::Ref<const Eigen::VectorXf>& flat) {
  if (flat.size() != parameter_count()) {
    throw std::invalid_argument("policy expects " + std::to_string(parameter_count()) +
                                " parameters, got " + std::to_string(flat.size()));
  }
  if (!flat.allFinite()) throw std::invalid_argument("policy parameters must be finite");
  mean_net_.set_parameters(flat.head(mean_net_.parameter_count()));
  log_std_ = flat.tail(log_std_.size());
}

void GaussianPolicy::sample(const Eigen::Ref<const Eigen::VectorXf>& obs, MlpWorkspace& ws,
                            NormalSampler& noise, Eigen::Ref<Eigen::VectorXf> action,
                            float& log_prob) const {
  const Eigen::VectorXf& mu = mean(obs, ws);
  double lp = 0.0;
  for (Eigen::Index k = 0; k < mu.size(); ++k) {
    const double eps = noise.next();
    action(k) = mu(k) + std::exp(log_std_(k)) * static_cast<float>(eps);
    lp += -0.5 * eps * eps - log_std_(k) - kHalfLog2Pi;
  }
  log_prob = static_cast<float>(lp);
}

double GaussianPolicy::entropy() const {
  return log_std_.cast<double>().sum() + static_cast<double>(log_std_.size()) * (0.5 + kHalfLog2Pi);
}

void GaussianPolicy::log_prob(const Eigen::Ref<const Eigen::MatrixXf>& obs,
                              const Eigen::Ref<const Eigen::MatrixXf>& actions,
                              GaussianBatch& batch) const {
  mean_net_.forward(obs, batch.mean_acts);
  const Eigen::MatrixXf& mu = batch.mean_acts.output();
  if (actions.rows() != mu.rows() || actions.cols() != mu.cols()) {
    throw std::invalid_argument("actions do not match the observation batch");
  }
  const Eigen::ArrayXf inv_std = (-log_std_).array().exp();
  const float constant = -log_std_.sum() - static_cast<float>(log_std_.size()) * kHalfLog2Pi;
  // z = (a - mu) / std, per action row; reuse mean_grad as scratch for z.
  batch.mean_grad = actions - mu;
  batch.mean_grad.array().colwise() *= inv_std;
  batch.log_prob = (-0.5f * batch.mean_grad.array().square().colwise().sum()).matrix();
  batch.log_prob.array() += constant;
}

void GaussianPolicy::backward(GaussianBatch& batch,
                              const Eigen::Ref<const Eigen::MatrixXf>& actions,
                              const Eigen::Ref<const Eigen::RowVectorXf>& dlog_prob,
                              double dentropy, Eigen::Ref<Eigen::VectorXf> grad) const {
  if (grad.size() != parameter_count() || dlog_prob.size() != actions.cols()) {
    throw std::invalid_argument("policy gradient or upstream weights have the wrong length");
  }
  const Eigen::MatrixXf& mu = batch.mean_acts.output();
  const Eigen::ArrayXf inv_var = (-2.0f * log_std_).array().exp();
  const Eigen::Index n_mean = mean_net_.parameter_count();
  // d log_prob / d log_std_k = z_k^2 - 1, with z = (a - mu) / std.
  batch.mean_grad = actions - mu;
  for (Eigen::Index k = 0; k < log_std_.size(); ++k) {
    const double zz = (batch.mean_grad.row(k).array().square() * inv_var(k))
                          .cast<double>()
                          .matrix()
                          .dot(dlog_prob.cast<double>());
    grad(n_mean + k) += static_cast<float>(zz - dlog_prob.cast<double>().sum() + dentropy);
  }
  // d log_prob / d mu = (a - mu) / var.
  batch.mean_grad.array().colwise() *= inv_var;
  batch.mean_grad.array().rowwise() *= dlog_prob.array();
  mean_net_.backward(batch.mean_acts, batch.mean_grad, grad.head(n_mean));
}

}  // namespace eco::learn
