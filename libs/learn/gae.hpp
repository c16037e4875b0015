#pragma once
// Generalised advantage estimation (Schulman et al. 2016) over the segments of a rollout batch.
#include <span>
#include <vector>

#include "learn/rollout_batch.hpp"

namespace eco::learn {

struct AdvantageEstimate {
  std::vector<float> advantages;  // A_t, one per step
  std::vector<float> returns;     // A_t + V(s_t): the critic's regression targets
};

// `values` holds V(s_t) per step; `final_values` V(final observation) per segment, used only
// for truncated segments (a terminal segment's next value is 0). A step spanning d environment
// steps (`durations`, see rollout_batch.hpp) reaches the next one discounted by γ^d, and its
// successor's advantage enters by (γλ)^d. Sums run in double.
AdvantageEstimate estimate_advantages(std::span<const float> rewards,
                                      std::span<const float> durations,
                                      std::span<const float> values,
                                      std::span<const Segment> segments,
                                      std::span<const float> final_values, double gamma,
                                      double lambda);

}  // namespace eco::learn
