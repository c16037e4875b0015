#include "learn/gae.hpp"

#include <cmath>
#include <stdexcept>

namespace eco::learn {

AdvantageEstimate estimate_advantages(std::span<const float> rewards,
                                      std::span<const float> durations,
                                      std::span<const float> values,
                                      std::span<const Segment> segments,
                                      std::span<const float> final_values, double gamma,
                                      double lambda) {
  if (values.size() != rewards.size() || durations.size() != rewards.size() ||
      final_values.size() != segments.size()) {
    throw std::invalid_argument(
        "GAE: one value and duration per step and one final value per segment needed");
  }
  AdvantageEstimate out;
  out.advantages.resize(rewards.size());
  out.returns.resize(rewards.size());
  std::size_t begin = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const std::size_t end = begin + segments[s].step_count;
    if (end > rewards.size()) throw std::invalid_argument("GAE: segments exceed the steps");
    double next_value = segments[s].end == SegmentEnd::truncated ? final_values[s] : 0.0;
    double gae = 0.0;
    for (std::size_t t = end; t-- > begin;) {
      const double d = durations[t];
      const double delta = rewards[t] + std::pow(gamma, d) * next_value - values[t];
      gae = delta + std::pow(gamma * lambda, d) * gae;
      out.advantages[t] = static_cast<float>(gae);
      out.returns[t] = static_cast<float>(gae + values[t]);
      next_value = values[t];
    }
    begin = end;
  }
  if (begin != rewards.size()) throw std::invalid_argument("GAE: segments do not cover the steps");
  return out;
}

}  // namespace eco::learn
