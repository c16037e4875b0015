#include "control/control_noise.hpp"

#include <cmath>

#include "common/rng.hpp"

namespace eco::control {

ControlNoiseParams read_control_noise(const config::Section& s) {
  ControlNoiseParams p;
  p.sigma2 = s.number_or("sigma2", {0.0, 25.0}, 0.0);
  p.bias_mean = s.number_or("bias_mean", {-5.0, 5.0}, 0.0);
  p.bias_variance = s.number_or("bias_variance", {0.0, 25.0}, 0.0);
  p.seed = static_cast<std::uint64_t>(s.integer_or("seed", {0, 1e15}, 1));
  s.reject_unknown_keys();
  return p;
}

ControlNoise::ControlNoise(const ControlNoiseParams& params, const std::string& scenario_id,
                           std::uint64_t episode_seed)
    : params_(params),
      stream_seed_(derive_seed(params.seed, scenario_id, episode_seed)),
      control_(derive_seed(stream_seed_, "control-noise")) {}

double ControlNoise::perturb(const std::string& vehicle_id, double accel) {
  auto bias = bias_.find(vehicle_id);
  if (bias == bias_.end()) {
    // From the vehicle's own stream: its bias does not depend on which AVs came before it.
    learn::NormalSampler draw(derive_seed(stream_seed_, "bias:" + vehicle_id));
    const double b = params_.bias_mean + std::sqrt(params_.bias_variance) * draw.next();
    bias = bias_.emplace(vehicle_id, b).first;
  }
  // The per-command stream advances only when σ² > 0, so a bias-only run draws no control noise.
  const double noise = params_.sigma2 > 0.0 ? std::sqrt(params_.sigma2) * control_.next() : 0.0;
  return accel + bias->second + noise;
}

}  // namespace eco::control
