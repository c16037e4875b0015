#pragma once
// Adam over a flat parameter vector, and the global gradient-norm clip PPO applies before it.
#include <Eigen/Core>

namespace eco::learn {

struct AdamConfig {
  double learning_rate = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  // 1e-5 rather than the textbook 1e-8, as PPO implementations use: it damps the first steps of
  // parameters whose gradients are nearly zero.
  double eps = 1e-5;
};

class Adam {
 public:
  Adam(Eigen::Index parameter_count, AdamConfig config);

  // params -= lr * m_hat / (sqrt(v_hat) + eps), with the bias-corrected moments of `grad`.
  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grad);

  void set_learning_rate(double lr) { config_.learning_rate = lr; }
  const AdamConfig& config() const { return config_; }
  long step_count() const { return steps_; }
  // The moment estimates, for checkpoints: restore() continues exactly where step() left off.
  const Eigen::VectorXf& first_moment() const { return m_; }
  const Eigen::VectorXf& second_moment() const { return v_; }
  // Throws std::invalid_argument for moments of the wrong length, non-finite or negative ones.
  void restore(Eigen::VectorXf first, Eigen::VectorXf second, long steps);

 private:
  AdamConfig config_;
  Eigen::VectorXf m_;
  Eigen::VectorXf v_;
  long steps_ = 0;
};

// Scales `grad` down so that its Euclidean norm is at most `max_norm`; returns the norm it had.
double clip_grad_norm(Eigen::Ref<Eigen::VectorXf> grad, double max_norm);

}  // namespace eco::learn
