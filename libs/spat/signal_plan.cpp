#include "spat/signal_plan.hpp"

#include <limits>
#include <stdexcept>

namespace eco::spat {

double SignalPlan::cycle_s() const {
  double total = 0.0;
  for (const auto& p : phases) total += p.duration_s;
  return total;
}

LinkColour colour_of(char s) {
  if (s == 'G' || s == 'g') return LinkColour::green;
  if (s == 'y' || s == 'Y' || s == 'u') return LinkColour::yellow;
  return LinkColour::red;
}

MovementTiming movement_timing(const SignalPlan& plan, std::size_t phase, double remaining_s,
                               std::size_t link) {
  if (phase >= plan.phases.size()) throw std::out_of_range("signal plan has no such phase");
  for (const auto& p : plan.phases) {
    if (link >= p.state.size()) throw std::out_of_range("signal plan has no such link");
  }
  const std::size_t n = plan.phases.size();
  const auto colour_at = [&](std::size_t k) { return colour_of(plan.phases[k % n].state[link]); };

  MovementTiming t;
  t.colour = colour_at(phase);
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Walk forward through at most two cycles: the rest of this colour, then the next green.
  double elapsed = remaining_s;
  std::size_t k = phase;
  while (k < phase + 2 * n && colour_at(k + 1) == t.colour)
    elapsed += plan.phases[++k % n].duration_s;
  t.time_to_change_s = k < phase + 2 * n ? elapsed : inf;
  if (t.colour == LinkColour::green) {
    t.time_to_green_s = 0.0;
    t.green_duration_s = t.time_to_change_s;
    return t;
  }
  while (k < phase + 2 * n && colour_at(k + 1) != LinkColour::green) {
    elapsed += plan.phases[++k % n].duration_s;
  }
  if (k >= phase + 2 * n) {
    t.time_to_green_s = t.green_duration_s = inf;
    return t;
  }
  t.time_to_green_s = elapsed;
  double green = 0.0;
  std::size_t g = k + 1;
  for (; g < k + 1 + n && colour_at(g) == LinkColour::green; ++g)
    green += plan.phases[g % n].duration_s;
  t.green_duration_s = green;
  return t;
}

}  // namespace eco::spat
