#pragma once
// The simulator service: one SUMO episode in lockstep with the deployed services. Each tick it
// publishes the signal controllers, one frame with every AV's perception, every vehicle's state,
// then the clock; it waits for that tick's commands until the deadline, applies them, and steps. An
// AV whose command is late, missing or invalid falls back to the configured controller and the miss
// is counted: the simulator never waits on a dead service.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "control/policy.hpp"
#include "dds/participant.hpp"
#include "dds/peer_watch.hpp"
#include "eval/eval_config.hpp"
#include "idl/controlPubSubTypes.h"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "sumo/av_fleet.hpp"
#include "sumo/episode.hpp"
#include "sumo/traffic_lights.hpp"

namespace eco::simulator {

struct SimulatorConfig {
  dds::ParticipantOptions dds;
  eval::EvalConfig evaluation;
  int deadline_ms = 200;
  // A tick unanswered this long goes out again (resend_tick), until the deadline.
  int resend_ms = 50;
  // How long a tick polls for its commands before it blocks (ArrivalQueue::wait): most answers
  // come within a loopback round trip, and waking a blocked thread adds to every one.
  int command_poll_us = 300;
  std::string fallback = "idm";
  double max_accel_m_s2 = 2.6;
  double max_decel_m_s2 = 4.5;
  double wait_for_policy_s = 10.0;
  double realtime_factor = 0.0;  // 0: as fast as possible
  std::string av_type = "av";    // vehicles of this SUMO type are the AVs
  int expected_policies = 1;     // policy processes to wait for before the first tick
  int expected_monitors = 0;     // emission monitors to wait for before the first tick
  // A simulator flat out may run at most this many ticks ahead of its slowest monitor: every
  // that many ticks it waits (up to monitor_wait_ms) until the monitors have acknowledged every
  // vehicle state and clock. Without it a monitor that falls behind loses datagrams, and the
  // repairs of a reliable writer then slow both sides down together (seen in containers).
  // 0: never waits.
  int monitor_window_ticks = 200;
  int monitor_wait_ms = 2000;
  // The scenario run when the command line names none.
  std::filesystem::path default_catalog;
  std::string default_scenario;
};

SimulatorConfig load_simulator_config(const std::filesystem::path& file);

struct LockstepCounts {
  std::uint64_t applied = 0;                  // valid commands applied
  std::uint64_t missed = 0;                   // AV-ticks that fell back
  std::uint64_t invalid = 0;                  // commands refused (NaN, out of range, wrong tick)
  std::uint64_t duplicated = 0;               // a second command for the same AV and tick
  std::uint64_t stale_spat = 0;               // applied commands decided without the tick's SPaT
  std::uint64_t resent = 0;                   // ticks sent again, unanswered after resend_ms
  std::uint64_t monitor_waits_timed_out = 0;  // windows the monitors did not catch up within
};

// The AV controller of an episode run over DDS.
class DdsLockstep final : public sumo::AvController {
 public:
  DdsLockstep(const SimulatorConfig& config, dds::Participant& participant, std::string episode_id);
  void before_step(double time_s) override;
  void after_step() override;
  void prepare_next_step(double time_s) override;
  long limited_commands() const override { return fleet_.limited_commands(); }
  const LockstepCounts& counts() const { return counts_; }
  // The last tick whose clock went out (the end event names it, so that a monitor knows when it
  // has heard the whole episode); none before the first.
  struct ClockTick {
    std::uint64_t tick = 0;
    double time_s = 0.0;
  };
  const std::optional<ClockTick>& last_clock() const { return last_clock_; }
  void wait_for_peers();
  // Until the monitors have acknowledged every vehicle state and clock, or `until` passes (false
  // then): at the episode's end, and every monitor_window_ticks.
  bool wait_delivered(std::chrono::steady_clock::time_point until);

 private:
  void open_tick();
  void publish_signals();
  void resend_tick();
  void publish_tick(const std::vector<sumo::LocalPerception>& avs, double now);
  void publish_maps();
  void keep_monitors_in_window();
  void report_fallback(std::size_t fell_back, std::size_t avs);
  std::map<std::string, eco_msgs::control::ActuationCommand> collect_commands(
      const std::vector<sumo::LocalPerception>& avs);

  const SimulatorConfig& config_;
  std::string episode_id_;
  sumo::AvFleet fleet_;
  sumo::TrafficLights lights_;
  bool lights_loaded_ = false;
  std::unique_ptr<control::Policy> fallback_;
  std::uint64_t tick_ = 0;
  // The tick published and not yet stepped: what went out (for resend_tick()) and the
  // perceptions its commands answer (none yet between its signal states and its perception).
  struct OpenTick {
    std::uint64_t tick;
    std::vector<eco_msgs::sim::SignalController> signals;
    std::optional<eco_msgs::v2x::PerceptionFrame> perception;
    std::optional<std::vector<sumo::LocalPerception>> avs;
  };
  std::optional<OpenTick> open_;
  std::optional<ClockTick> last_clock_;
  // The peers of the lockstep, logged when they come and go.
  dds::PeerWatch policies_{"eco-simulator", "the policy service"};
  dds::PeerWatch spat_service_{"eco-simulator", "the SPaT service"};
  LockstepCounts counts_;
  bool falling_back_ = false;
  std::uint64_t fallback_since_ = 0;
  dds::Writer<eco_msgs::sim::SignalController, eco_msgs::sim::SignalControllerPubSubType> signals_;
  dds::Writer<eco_msgs::v2x::PerceptionFrame, eco_msgs::v2x::PerceptionFramePubSubType> perception_;
  dds::Writer<eco_msgs::v2x::VehicleState, eco_msgs::v2x::VehicleStatePubSubType> states_;
  dds::Writer<eco_msgs::sim::Clock, eco_msgs::sim::ClockPubSubType> clock_;
  dds::Writer<eco_msgs::v2x::IntersectionMap, eco_msgs::v2x::IntersectionMapPubSubType> maps_;
  dds::Reader<eco_msgs::control::CommandBatch, eco_msgs::control::CommandBatchPubSubType> commands_;
};

}  // namespace eco::simulator
