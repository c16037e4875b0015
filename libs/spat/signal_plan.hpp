#pragma once
// Signal phase and timing from a fixed-time plan: for each controlled link (a signal group in
// J2735 terms) its current state, when it next turns green and for how long. The roadside unit
// (eco-spat) broadcasts this; the nominal controller acts on it.
#include <string>
#include <vector>

namespace eco::spat {

struct PlanPhase {
  double duration_s = 0.0;
  std::string state;  // one of G g y r (and SUMO's other letters) per link
};

// A fixed-time program: phases in order, repeating.
struct SignalPlan {
  std::vector<PlanPhase> phases;
  double cycle_s() const;
};

enum class LinkColour { green, yellow, red };

// What a vehicle approaching on one link needs to know about its signal.
struct MovementTiming {
  LinkColour colour = LinkColour::red;
  // Green now: 0. Otherwise seconds until the next green starts.
  double time_to_green_s = 0.0;
  // Green now: seconds until it ends. Otherwise the duration of the next green.
  double green_duration_s = 0.0;
  // Seconds until the current colour changes.
  double time_to_change_s = 0.0;
};

}  // namespace eco::spat
