#pragma once
// Noise on the AVs' accelerations, for the robustness study of the paper (Figure 4): control
// noise ε_c ~ N(0, σ²) drawn afresh for every command, and bias noise ε_b ~ N(μ, v) drawn once
// per vehicle — a miscalibrated actuator keeps its offset; a fresh draw every step would only be
// control noise with a shifted mean. The paper writes N(μ, 0.3) like N(0, σ²), so v = 0.3 is a
// variance.
#include <cstdint>
#include <map>
#include <string>

#include "config/yaml_section.hpp"
#include "learn/normal.hpp"

namespace eco::control {

struct ControlNoiseParams {
  double sigma2 = 0.0;         // variance of the per-command noise, (m/s²)²
  double bias_mean = 0.0;      // μ, m/s²
  double bias_variance = 0.0;  // v, (m/s²)²
  std::uint64_t seed = 1;
  bool active() const { return sigma2 > 0.0 || bias_mean != 0.0 || bias_variance > 0.0; }
};

// `control_noise:` of an evaluation config (every key optional; absent: no noise).
ControlNoiseParams read_control_noise(const config::Section& section);

class ControlNoise {
 public:
  // The streams derive from the params' seed, the scenario and the episode seed: each episode
  // replays exactly, and no two episodes share a stream.
  ControlNoise(const ControlNoiseParams& params, const std::string& scenario_id,
               std::uint64_t episode_seed);
  // The acceleration a vehicle's actuator delivers for a commanded one.
  double perturb(const std::string& vehicle_id, double accel_m_s2);

 private:
  ControlNoiseParams params_;
  std::uint64_t stream_seed_;
  learn::NormalSampler control_;
  std::map<std::string, double> bias_;
};

}  // namespace eco::control
