#pragma once
// The bound on a stop at a permissive line that SUMO 1.15's IDM lacks. A driver waiting at a closed
// permissive link (a 'g' green: yield to oncoming traffic) aims to stop 0.1 m short of the line at
// IDM's stop speed, which SUMO integrates in sub-steps (`stepping`) and does not bound by the gap
// (that check is commented out in its MSCFModel_IDM::stopSpeed). Creeping up to the line, a
// sub-step that ends at rest is followed by one at IDM's full acceleration (its desired gap is zero
// at standstill), so the step can end past the line, on the junction's internal lane, from where
// SUMO lets the driver go on across the oncoming traffic it was yielding to. Before every step
// this asks SUMO for that stop speed of the first vehicle before each permissive line and, where
// a step at it would carry the vehicle past its stopping point, caps the vehicle's speed for the
// step at what reaches that point. Every vehicle SUMO drives there gets it, human or AV (an AV
// at a permissive green is left to SUMO's driver model, av_fleet.hpp). The cap is SUMO's own
// speed bounded by the gap: a vehicle that was about to pass reaches its line a moment later.
#include <map>
#include <string>
#include <vector>

namespace eco::sumo {

class PermissiveStopBound {
 public:
  explicit PermissiveStopBound(double step_s) : step_s_(step_s) {}
  // Before a controller acts: the vehicles capped for the last step go back to their driver
  // model.
  void release();
  // After the controller, right before the step.
  void apply();

 private:
  double step_s_;
  // Per signal: the incoming lanes of each link index, read once (the network does not change
  // during an episode).
  std::map<std::string, std::vector<std::vector<std::string>>> incoming_;
  bool loaded_ = false;  // a network without signals has no incoming lanes to read again
  std::vector<std::string> capped_;  // this step
  void load_signals();
};

}  // namespace eco::sumo
