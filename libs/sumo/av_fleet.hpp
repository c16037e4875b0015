#pragma once
// The AVs a controller commands at one step, what each of them perceives, and how a decision
// reaches SUMO: setSpeed(v + a·dt) with SUMO's safety checks on (never Vehicle::setAcceleration:
// in SUMO 1.15 it delivers about half the requested acceleration), or setSpeed(-1) to leave the
// vehicle to SUMO's own driver model. Past its last signal an AV is handed back to SUMO for good.
// The safety layer: SUMO's checks stay on for commanded vehicles (speed mode 31: the safe speed
// behind the leader, the vehicle type's acceleration and deceleration bounds, right of way and no
// passing a red light), so a command that would be unsafe is held back by SUMO; such commands are
// counted as limited.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "control/control_noise.hpp"
#include "control/perception.hpp"

namespace eco::sumo {

// An AV's perception from its own sensors, and which signal group it approaches (SPaT is
// joined in by whoever holds the SPaT).
struct LocalPerception {
  std::string vehicle_id;
  control::Perception perception;  // `signal` left empty
  std::string intersection_id;     // empty without a signal ahead
  int signal_group = -1;
};

LocalPerception perceive(const std::string& vehicle_id);

class AvFleet {
 public:
  AvFleet(std::string av_type, double step_s);
  // The AVs with a signal ahead, in SUMO's vehicle order.
  std::vector<std::string> controllable();
  // Applies one decision: an acceleration, or none for SUMO's driver model this step. With
  // control noise set, every commanded acceleration passes through it here, the one place where
  // a command becomes a speed; a step left to SUMO's driver model gets none.
  void apply(const std::string& vehicle_id, double speed_m_s, std::optional<double> accel_m_s2);
  void set_control_noise(control::ControlNoise noise) { noise_.emplace(std::move(noise)); }
  // After the step: counts the commands SUMO's safety checks did not deliver as commanded.
  void settle();
  // Commands whose speed SUMO's safety checks changed (by more than 0.01 m/s) so far.
  long limited_commands() const { return limited_; }

 private:
  std::string av_type_;
  double step_s_;
  std::set<std::string> released_;
  std::optional<control::ControlNoise> noise_;
  std::vector<std::pair<std::string, double>> commanded_;  // this step: vehicle → speed
  long limited_ = 0;
};

}  // namespace eco::sumo
