#pragma once
// Drives the AVs of a running simulation with a control::Policy in this process: before each
// step every controllable AV is perceived, joined with its intersection's SPaT (encoded and
// decoded exactly as the deployment does over DDS), and commanded.
#include <optional>

#include "control/control_noise.hpp"
#include "control/policy.hpp"
#include "spat/impairments.hpp"
#include "sumo/av_fleet.hpp"
#include "sumo/episode.hpp"
#include "sumo/traffic_lights.hpp"

namespace eco::sumo {

// An AV's perception with its intersection's SPaT joined, as the deployment would see it.
control::Perception perceive_with_spat(const std::string& vehicle_id,
                                       const std::map<std::string, spat::SpatFrame>& spat,
                                       double now_s);

class PolicyController final : public AvController {
 public:
  // `noise` perturbs every commanded acceleration; `spat_link` stands between the signals and the
  // AVs' SPaT (delay, loss, timing noise). Both absent: the unimpaired evaluation.
  PolicyController(control::Policy& policy, std::string av_type, double step_s,
                   control::SafeFollowing safety, std::optional<control::ControlNoise> noise = {},
                   std::optional<spat::ImpairedReceiver> spat_link = {});
  void before_step(double time_s) override;
  void after_step() override { fleet_.settle(); }
  long commands() const { return commands_; }
  long limited_commands() const override { return fleet_.limited_commands(); }

 private:
  control::Policy& policy_;
  AvFleet fleet_;
  TrafficLights lights_;
  bool lights_loaded_ = false;
  std::optional<spat::ImpairedReceiver> spat_link_;
  std::uint64_t tick_ = 0;
  std::uint64_t step_ = 0;
  long commands_ = 0;
};

}  // namespace eco::sumo
