#pragma once
// The signal controllers of the loaded simulation, as fixed-time plans and current states.
#include <map>
#include <string>

#include "spat/spat_frame.hpp"

namespace eco::sumo {

class TrafficLights {
 public:
  // Reads every traffic light's active program once (after a load).
  void load();
  // Each controller's plan and where it stands now.
  std::map<std::string, spat::ControllerState> states() const;
  // SPaT of every intersection at `tick`, as the roadside units would broadcast it.
  std::map<std::string, spat::SpatFrame> spat(std::uint64_t tick) const;

 private:
  std::map<std::string, spat::SignalPlan> plans_;
};

}  // namespace eco::sumo
