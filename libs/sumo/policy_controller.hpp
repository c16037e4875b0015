#pragma once
// Drives the AVs of a running simulation with a control::Policy: before each step, every AV that
// still has a signal ahead is perceived through libsumo and commanded setSpeed(v + a·dt) with
// SUMO's safety checks on (never Vehicle::setAcceleration: in SUMO 1.15 it delivers about half
// the requested acceleration). Past its stop line an AV is handed back to SUMO's IDM.
#include <map>
#include <set>
#include <string>

#include "control/policy.hpp"
#include "spat/signal_plan.hpp"
#include "sumo/episode.hpp"

namespace eco::sumo {

// Builds an AV's perception from the simulation state, with SPaT from the plans in `plans`.
control::Perception perceive(const std::string& vehicle_id,
                             const std::map<std::string, spat::SignalPlan>& plans);
// The active fixed-time program of a traffic light, as loaded in SUMO.
spat::SignalPlan signal_plan(const std::string& tls_id);

class PolicyController final : public AvController {
 public:
  PolicyController(control::Policy& policy, std::string av_type, double step_s);
  void before_step(double time_s) override;
  long commands() const { return commands_; }

 private:
  control::Policy& policy_;
  std::string av_type_;
  double step_s_;
  std::map<std::string, spat::SignalPlan> plans_;
  std::set<std::string> released_;
  long commands_ = 0;
};

}  // namespace eco::sumo
