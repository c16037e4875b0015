#include "spat/signal_plan.hpp"

namespace eco::spat {

double SignalPlan::cycle_s() const {
  double total = 0.0;
  for (const auto& p : phases) total += p.duration_s;
  return total;
}

}  // namespace eco::spat
