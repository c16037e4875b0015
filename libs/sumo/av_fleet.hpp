#pragma once
// The AVs a controller commands at one step, what each of them perceives, and how a decision
// reaches SUMO: setSpeed(v + a·dt) through the safety layer below (never Vehicle::setAcceleration:
// in SUMO 1.15 it delivers about half the requested acceleration), or setSpeed(-1) to leave the
// vehicle to SUMO's own driver model. Past its last signal an AV is handed back to SUMO for good.
// The safety layer: every command, control noise included, first passes the AV's own bounds behind
// its leader and before a red stop line (control/safe_following.hpp); SUMO then applies it with its
// other checks on (speed mode 26: the vehicle type's acceleration bound, right of way and no
// passing a red light) and its own safe-speed check off, which would be the human drivers' IDM.
// Near a junction that a foe is already crossing, all of SUMO's checks stay on: its safe speed is
// where the junction's yielding lives. Approaching a permissive green (yield to oncoming traffic)
// the AV is left to SUMO's driver model altogether, command ignored: whether a gap in the oncoming
// stream is wide enough is SUMO's gap acceptance to judge, as for the human drivers. A commanded
// speed there, even with every check on, let an AV creep to its line and start across in the
// last half second of the green in front of an oncoming car (a0257-p100 of the paper suite).
// Commands SUMO still changes are counted as limited. A vehicle left to its driver model gets all
// checks back, and brakes no harder than the layer's comfortable deceleration: the fleet sets it
// as the AV type's emergency deceleration (SUMO's IDM would stop at up to 9 m/s² at a yellow
// onset). That bound holds for a yielding AV too, whose speed SUMO's checks keep within it.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "control/control_noise.hpp"
#include "control/perception.hpp"
#include "control/safe_following.hpp"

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
  AvFleet(std::string av_type, double step_s, control::SafeFollowing safety);
  // The AVs with a signal ahead, in SUMO's vehicle order.
  std::vector<std::string> controllable();
  // Applies one decision: an acceleration, or none for SUMO's driver model this step (an AV
  // approaching a permissive green gets the driver model whatever it is commanded). With
  // control noise set, every commanded acceleration passes through it here, the one place where
  // a command becomes a speed; a step left to SUMO's driver model gets none. `perception`: what
  // the vehicle perceived this step, for its safety layer.
  void apply(const std::string& vehicle_id, const control::Perception& perception,
             std::optional<double> accel_m_s2);
  // Whether apply() leaves the AV to SUMO's driver model this step whatever it is commanded
  // (approaching a permissive green): a command then has no consequence.
  bool ignores_commands(const std::string& vehicle_id) const {
    return gap_seeking_.contains(vehicle_id);
  }
  void set_control_noise(control::ControlNoise noise) { noise_.emplace(std::move(noise)); }
  // After the step: counts the commands SUMO's safety checks did not deliver as commanded.
  void settle();
  // Commands whose speed SUMO's safety checks changed (by more than 0.01 m/s) so far.
  long limited_commands() const { return limited_; }

 private:
  std::string av_type_;
  double step_s_;
  control::SafeFollowing safety_;
  bool took_over_ = false;  // the AV type's braking bounded for this simulation
  std::set<std::string> released_;
  // Left to all of SUMO's checks this step: near a junction a foe is crossing.
  std::set<std::string> yielding_;
  // Left to SUMO's driver model this step, whatever commanded: approaching a permissive green.
  std::set<std::string> gap_seeking_;
  double junction_watch_m(double speed_m_s) const;
  bool foe_in_junction(const std::string& tls_id, int link_index);
  // Per signal and link index: the internal lanes crossing or merging with the link's own.
  std::map<std::pair<std::string, int>, std::vector<std::string>> junction_foes_;
  std::map<std::string, int> speed_mode_;  // SUMO speed mode set, where not the default
  void set_speed_mode(const std::string& vehicle_id, int mode);
  std::optional<control::ControlNoise> noise_;
  std::vector<std::pair<std::string, double>> commanded_;  // this step: vehicle → speed
  long limited_ = 0;
};

}  // namespace eco::sumo
