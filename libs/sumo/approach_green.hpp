#pragma once
// The signal-free reference of an approach: every signal holds the links from the studied
// approach green and every other link red, for the whole episode. The approach's vehicles then
// never meet a red, and no vehicle from another approach enters the junction across them. What
// a method's CO2 per vehicle is above this reference is what the signal costs it: the headroom
// that anticipating the signal could at best recover, short of changing how the approach's
// vehicles drive where no signal is in the way.
#include <string>

namespace eco::sumo {

// After a load. Throws std::runtime_error if no signal controls a link from `approach_edge`.
void hold_approach_green(const std::string& approach_edge);

}  // namespace eco::sumo
