#include "learn/ppo_loss.hpp"

#include <algorithm>
#include <cmath>

namespace eco::learn {

LossTerms PpoLoss::evaluate(const GaussianPolicy& actor, const Mlp& critic, const Minibatch& mb,
                            bool train_actor, Eigen::Ref<Eigen::VectorXf> actor_grad,
                            Eigen::Ref<Eigen::VectorXf> critic_grad) {
  const Eigen::Index m = mb.observations.cols();
  const double inv_m = 1.0 / static_cast<double>(m);
  const double eps = config_.clip_range;
  LossTerms t;

  actor.log_prob(mb.observations, mb.actions, actor_batch_);
  dlog_prob_.resize(m);
  double policy_sum = 0, kl_sum = 0;
  long clipped = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double log_ratio = static_cast<double>(actor_batch_.log_prob(i)) - mb.old_log_probs(i);
    const double ratio = std::exp(log_ratio);
    const double adv = mb.advantages(i);
    const double unclipped = ratio * adv;
    const double clipped_term = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * adv;
    policy_sum -= std::min(unclipped, clipped_term);
    // Where the clipped term is the smaller one the ratio lies outside the interval, so that
    // term is constant and passes no gradient.
    dlog_prob_(i) = unclipped <= clipped_term ? static_cast<float>(-unclipped * inv_m) : 0.0f;
    kl_sum += (ratio - 1.0) - log_ratio;
    if (std::abs(ratio - 1.0) > eps) ++clipped;
  }
  t.policy = policy_sum * inv_m;
  t.approx_kl = kl_sum * inv_m;
  t.clip_fraction = static_cast<double>(clipped) * inv_m;
  t.entropy = actor.entropy();
  if (train_actor) {
    actor.backward(actor_batch_, mb.actions, dlog_prob_, -config_.entropy_coef, actor_grad);
  }

  critic.forward(mb.observations, critic_acts_);
  const Eigen::MatrixXf& v = critic_acts_.output();
  dvalue_.resize(m);
  const double c = config_.value_clip_range;
  const double dscale = 2.0 * config_.value_coef * inv_m;
  double value_sum = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double err = static_cast<double>(v(0, i)) - mb.returns(i);
    double loss = err * err;
    double grad = err;
    if (c > 0) {
      const double step = static_cast<double>(v(0, i)) - mb.old_values(i);
      const double clipped_err = mb.old_values(i) + std::clamp(step, -c, c) - mb.returns(i);
      if (clipped_err * clipped_err > loss) {
        loss = clipped_err * clipped_err;
        grad = std::abs(step) < c ? clipped_err : 0.0;
      }
    }
    value_sum += loss;
    dvalue_(i) = static_cast<float>(dscale * grad);
  }
  t.value = value_sum * inv_m;
  critic.backward(critic_acts_, Eigen::Map<const Eigen::MatrixXf>(dvalue_.data(), 1, m),
                  critic_grad);
  t.total = t.policy + config_.value_coef * t.value - config_.entropy_coef * t.entropy;
  return t;
}

}  // namespace eco::learn
