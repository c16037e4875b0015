#pragma once
// Safety events of a running simulation, counted from SUMO's state around every step, for every
// vehicle in the network (humans included: an AV that forces its follower into hard braking is
// as unsafe as one that brakes hard itself).
//   emergency brakes: a vehicle starts decelerating harder than the configured limit (one event
//     per braking manoeuvre, however many steps it lasts; a vehicle braking at the limit is not
//     counted for SUMO's rounding, below 0.01 m/s²), counted again apart for the AVs (an AV
//     braking hard is the controller's doing; a human braking hard may be its follower's
//     reaction to an AV, or the human drivers' own IDM at a yellow onset);
//   red-light violations: a vehicle leaves a signalised link's incoming lane for that link (its
//     internal junction lane, or its outgoing lane where the junction is crossed within a step)
//     while the link was red both before and after the step (so a vehicle crossing on the
//     yellow-to-red switch is not counted, and one still clearing the junction is not either).
// Collisions are SUMO's own count (Simulation::getCollidingVehiclesNumber) and stay with the
// episode runner.
#include <string>
#include <unordered_set>
#include <vector>

namespace eco::sumo {

struct SafetyCounts {
  long emergency_brakes = 0;     // every vehicle
  long av_emergency_brakes = 0;  // of them, by vehicles of the AV type
  long red_light_violations = 0;
};

class SafetyMonitor {
 public:
  // `emergency_decel_m_s2`: deceleration (positive) beyond which braking counts as emergency;
  // `av_type`: the AVs' SUMO vehicle type (empty: none).
  SafetyMonitor(double emergency_decel_m_s2, std::string av_type);
  // Reads the signalised links of the loaded network; call once after loading it.
  void load();
  void before_step();
  void after_step();
  const SafetyCounts& counts() const { return counts_; }

 private:
  struct Link {
    std::size_t signal;  // index into signals_
    std::size_t index;   // into that program's state string
    std::string via_lane, to_lane;
    bool red_before = false;
  };
  // The links leaving one incoming lane. Grouped so that a step asks SUMO once per lane, not
  // once per link, for the vehicles that might run a red light (this runs every step of every
  // evaluated episode).
  struct IncomingLane {
    std::string id;
    std::vector<Link> links;
    std::vector<std::string> vehicles;  // on the lane before the step, while a link of it is red
  };
  struct Signal {
    std::string tls;
    std::string state;  // the program's state string at the latest step
  };
  bool is_red(const Link& link) const;

  double emergency_decel_m_s2_;
  std::string av_type_;
  std::vector<IncomingLane> lanes_;
  std::vector<Signal> signals_;
  std::unordered_set<std::string> braking_;      // vehicles beyond the limit at the previous step
  std::unordered_set<std::string> braking_now_;  // reused every step
  SafetyCounts counts_;
};

}  // namespace eco::sumo
