#include "spat/signal_plan.hpp"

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

}  // namespace eco::spat
