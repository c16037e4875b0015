#include "simulator_node.hpp"

#include <chrono>
#include <iostream>
#include <set>
#include <thread>

#include "dds/topics.hpp"
#include "scenario/routes.hpp"
#include "service/service_config.hpp"
#include "sumo/sumo_api.hpp"
#include "v2x/convert.hpp"

namespace eco::simulator {
namespace {

// The key of this simulator's clock and perception frames.
constexpr const char* kSimulationId = "eco-simulator";

}  // namespace

SimulatorConfig load_simulator_config(const std::filesystem::path& file) {
  const config::Section root = config::load_file(file);
  SimulatorConfig c;
  c.dds = service::read_dds_options(root, "eco-simulator");
  const auto evaluation =
      service::config_relative(root, root.text_or("evaluation", "../eval/default.yaml"));
  if (!std::filesystem::exists(evaluation)) {
    throw root.error("evaluation", "file " + evaluation.string() + " does not exist");
  }
  c.evaluation = eval::load_eval_config(evaluation);
  c.deadline_ms = static_cast<int>(root.integer_or("deadline_ms", {1, 60000}, c.deadline_ms));
  c.resend_ms = static_cast<int>(root.integer_or("resend_ms", {1, 60000}, c.resend_ms));
  c.command_poll_us =
      static_cast<int>(root.integer_or("command_poll_us", {0, 100000}, c.command_poll_us));
  c.fallback = root.choice_or("fallback", {"idm", "nominal"}, c.fallback);
  c.max_accel_m_s2 = root.number_or("max_accel_m_s2", {0.1, 20}, c.max_accel_m_s2);
  c.max_decel_m_s2 = root.number_or("max_decel_m_s2", {0.1, 20}, c.max_decel_m_s2);
  c.wait_for_policy_s = root.number_or("wait_for_policy_s", {0, 3600}, c.wait_for_policy_s);
  c.av_type = root.text_or("av_type", c.av_type);
  c.realtime_factor = root.number_or("realtime_factor", {0, 1000}, c.realtime_factor);
  c.monitor_window_ticks = static_cast<int>(
      root.integer_or("monitor_window_ticks", {0, 1000000}, c.monitor_window_ticks));
  c.monitor_wait_ms =
      static_cast<int>(root.integer_or("monitor_wait_ms", {1, 600000}, c.monitor_wait_ms));
  const config::Section scenario = root.section_or_empty("scenario");
  if (scenario.has("catalog")) {
    c.default_catalog = service::config_relative(root, scenario.text("catalog"));
  }
  c.default_scenario = scenario.text_or("id", "");
  scenario.reject_unknown_keys();
  root.reject_unknown_keys();
  return c;
}

DdsLockstep::DdsLockstep(const SimulatorConfig& config, dds::Participant& participant,
                         std::string episode_id)
    : config_(config),
      episode_id_(std::move(episode_id)),
      fleet_(config.av_type, config.evaluation.timing.step_s,
             config.evaluation.nominal.safe_following),
      signals_(participant, dds::topics::kSignalController),
      perception_(participant, dds::topics::kPerception),
      states_(participant, dds::topics::kVehicleState),
      clock_(participant, dds::topics::kClock),
      maps_(participant, dds::topics::kMap),
      commands_(participant, dds::topics::kCommand, dds::Delivery::on_arrival) {
  if (config.fallback == "nominal") {
    fallback_ = std::make_unique<control::NominalPolicy>(config.evaluation.nominal);
  }
}

void DdsLockstep::wait_for_peers() {
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.wait_for_policy_s);
  // Every endpoint of the first tick must be matched, or its volatile samples are lost: the
  // policies' readers of perception and writers of commands, a SPaT service, and the monitors'
  // readers of vehicle states and clock (a monitor started beside the simulator would otherwise
  // miss the first ticks: run flat out, hundreds of simulated seconds).
  const auto expected = static_cast<std::size_t>(std::max(config_.expected_policies, 0));
  const auto monitors = static_cast<std::size_t>(std::max(config_.expected_monitors, 0));
  const auto ready = [&] {
    return commands_.matched() >= expected && perception_.matched() >= expected &&
           signals_.matched() >= (expected > 0 ? 1u : 0u) && states_.matched() >= monitors &&
           clock_.matched() >= monitors;
  };
  while (!ready() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!ready()) {
    // Discovery (with DDS Security, authentication too) is slower than wait_for_policy_s: the
    // first ticks' samples may miss the unmatched endpoints.
    std::cerr << "eco-simulator: starting after " << config_.wait_for_policy_s
              << " s without every peer's endpoint matched (commands " << commands_.matched()
              << ", perception " << perception_.matched() << " of " << expected << "; SPaT service "
              << signals_.matched() << "; vehicle states " << states_.matched() << ", clock "
              << clock_.matched() << " of " << monitors << ")\n";
  }
}

bool DdsLockstep::wait_delivered(std::chrono::steady_clock::time_point until) {
  const bool states = states_.wait_acknowledged(until);
  return clock_.wait_acknowledged(until) && states;
}

// MAP: every signal-controlled lane with its length, speed limit and signal groups, once per
// episode (transient-local, so a late joiner still gets it).
void DdsLockstep::publish_maps() {
  const auto& lights = sumo::api().trafficlight;
  for (const auto& id : lights.getIDList()) {
    eco_msgs::v2x::IntersectionMap map;
    map.intersection_id(id);
    map.revision(1);
    std::map<std::string, std::vector<uint16_t>> groups;
    const auto links = lights.getControlledLinks(id);
    for (std::size_t i = 0; i < links.size(); ++i) {
      for (const auto& link : links[i]) groups[link.fromLane].push_back(static_cast<uint16_t>(i));
    }
    for (const auto& [lane, indices] : groups) {
      eco_msgs::v2x::LaneDescription d;
      d.lane_id(lane);
      d.approach_edge(sumo::api().lane.getEdgeID(lane));
      d.length_m(sumo::api().lane.getLength(lane));
      d.speed_limit_m_s(sumo::api().lane.getMaxSpeed(lane));
      const std::size_t n = std::min<std::size_t>(indices.size(), 8);  // the IDL's bound
      d.signal_groups().assign(indices.begin(), indices.begin() + static_cast<long>(n));
      map.lanes().push_back(d);
    }
    maps_.write(map);
  }
}

// The signal states of the coming tick, from which eco-spat computes its SPaT.
void DdsLockstep::publish_signals() {
  if (open_ && open_->tick == tick_) return;
  const double now = sumo::api().simulation.getTime();
  open_ = OpenTick{tick_, {}, std::nullopt, std::nullopt};
  for (const auto& [id, state] : lights_.states()) {
    open_->signals.push_back(v2x::to_message(state, tick_, now));
    signals_.write(open_->signals.back());
  }
}

// The tick's signal states and perception frame once more, for a peer that lost them (best
// effort on loopback) or had not yet matched this simulator when they went out (an episode's
// first tick). eco-spat and the policies answer a repeat with what they answered before.
void DdsLockstep::resend_tick() {
  for (const auto& s : open_->signals) signals_.write(s);
  if (open_->perception) perception_.write(*open_->perception);
  ++counts_.resent;
}

// Right after SUMO's step the signals of the next tick are known: sent now, eco-spat turns them
// into that tick's SPaT while the simulator does its own bookkeeping and perceives the AVs, so
// the SPaT hop is off the control loop's critical path.
void DdsLockstep::after_step() {
  fleet_.settle();
  publish_signals();
}

// The perception frame opens the tick for the policies, so it goes first (after the signal
// states, if not out yet): the vehicle states, for the monitor only, are written while the
// policies decide. The clock closes the tick for the monitor.
void DdsLockstep::publish_tick(const std::vector<sumo::LocalPerception>& avs, double now) {
  const auto& vehicle = sumo::api().vehicle;
  publish_signals();
  if (!avs.empty()) {
    open_->perception = v2x::to_message(avs, {kSimulationId, episode_id_, tick_, now});
    perception_.write(*open_->perception);
  }
  // Gathering every vehicle's state costs SUMO a lookup per vehicle and value, and the topic is
  // volatile: without a reader (an evaluation through the deployment has no monitor) there is no
  // one to tell.
  std::uint32_t states_written = 0;
  if (states_.matched() > 0) {
    for (const auto& id : vehicle.getIDList()) {
      eco_msgs::v2x::VehicleState s;
      s.vehicle_id(id);
      s.tick(tick_);
      s.time_s(now);
      s.vehicle_type(vehicle.getTypeID(id));
      s.is_av(s.vehicle_type() == config_.av_type);
      s.lane_id(vehicle.getLaneID(id));
      s.lane_position_m(vehicle.getLanePosition(id));
      s.speed_m_s(vehicle.getSpeed(id));
      s.accel_m_s2(vehicle.getAcceleration(id));
      const auto pos = vehicle.getPosition(id, false);
      s.x_m(pos.x);
      s.y_m(pos.y);
      s.sumo_co2_mg_per_s(vehicle.getCO2Emission(id));
      if (states_.write(s)) ++states_written;
    }
  }
  eco_msgs::sim::Clock clock;
  clock.simulation_id(kSimulationId);
  clock.episode_id(episode_id_);
  clock.tick(tick_);
  clock.time_s(now);
  clock.step_s(config_.evaluation.timing.step_s);
  clock.commands_applied(counts_.applied);
  clock.commands_missed(counts_.missed);
  clock.commands_stale_spat(counts_.stale_spat);
  clock.vehicle_states(states_written);
  clock_.write(clock);
  last_clock_ = ClockTick{tick_, now};
  keep_monitors_in_window();
}

void DdsLockstep::keep_monitors_in_window() {
  const auto window = static_cast<std::uint64_t>(config_.monitor_window_ticks);
  if (window == 0 || tick_ == 0 || tick_ % window != 0 || states_.matched() == 0) return;
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.monitor_wait_ms);
  if (wait_delivered(until)) return;
  // A monitor that is gone is unmatched within the participant lease; one that is alive but
  // slower than this gets the next window.
  if (counts_.monitor_waits_timed_out++ == 0) {
    std::cerr << "eco-simulator: tick " << tick_ << ": the monitors are more than " << window
              << " ticks behind after " << config_.monitor_wait_ms
              << " ms; going on (said once per episode)\n";
  }
}

std::map<std::string, eco_msgs::control::ActuationCommand> DdsLockstep::collect_commands(
    const std::vector<sumo::LocalPerception>& avs) {
  std::set<std::string> waiting;
  for (const auto& a : avs) waiting.insert(a.vehicle_id);
  std::map<std::string, eco_msgs::control::ActuationCommand> valid;
  std::set<std::string> answered;  // the policy processes whose batch for this tick is in
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.deadline_ms);
  const auto resend_after = std::chrono::milliseconds(config_.resend_ms);
  auto quiet_since = std::chrono::steady_clock::now();
  while (!waiting.empty()) {
    for (const auto& batch : commands_.take()) {
      if (batch.tick() < tick_) continue;  // late answer to an earlier tick: already fell back
      // A second batch of one process for this tick answers a resent frame: the same commands.
      if (batch.tick() == tick_ && !answered.insert(batch.policy_instance()).second) continue;
      quiet_since = std::chrono::steady_clock::now();
      for (const auto& c : batch.commands()) {
        if (const auto why =
                v2x::check_command(c, tick_, config_.max_accel_m_s2, config_.max_decel_m_s2)) {
          if (counts_.invalid++ % 100 == 0)
            std::cerr << "eco-simulator: refused a command for " << c.vehicle_id() << " from "
                      << batch.policy_instance() << ": " << *why << "\n";
          continue;
        }
        if (valid.contains(c.vehicle_id())) {
          ++counts_.duplicated;
          continue;
        }
        if (waiting.erase(c.vehicle_id()) == 1) valid[c.vehicle_id()] = c;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (waiting.empty() || now >= deadline) break;
    if (now - quiet_since >= resend_after) {
      resend_tick();
      quiet_since = now;
    }
    commands_.wait(
        std::min<std::chrono::nanoseconds>(
            {deadline - now, quiet_since + resend_after - now, std::chrono::milliseconds(5)}),
        std::chrono::microseconds(config_.command_poll_us));
  }
  return valid;
}

// Says when AVs start falling back and when commands resume, with the wall clock, so that a lost
// or recovered policy shows in the log with its timing.
void DdsLockstep::report_fallback(std::size_t fell_back, std::size_t avs) {
  const auto wall_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  if (fell_back > 0 && !falling_back_) {
    falling_back_ = true;
    fallback_since_ = tick_;
    std::cerr << "eco-simulator: tick " << tick_ << " wall_ms " << wall_ms << ": " << fell_back
              << " of " << avs << " AVs without a valid command, falling back to "
              << config_.fallback << "\n";
  } else if (fell_back == 0 && avs > 0 && falling_back_) {
    falling_back_ = false;
    std::cerr << "eco-simulator: tick " << tick_ << " wall_ms " << wall_ms
              << ": commands resumed after " << (tick_ - fallback_since_) << " ticks\n";
  }
}

// Perceives the AVs and publishes the tick: its signal states, the perception frame that the
// policies answer, the vehicle states and the clock.
void DdsLockstep::open_tick() {
  if (!lights_loaded_) {
    lights_.load();
    lights_loaded_ = true;
    publish_maps();
  }
  policies_.update(commands_.matched());
  spat_service_.update(signals_.matched());
  std::vector<sumo::LocalPerception> avs;
  for (const auto& id : fleet_.controllable()) {
    // A command would have no consequence: the AV gets SUMO's driver model for the coming step
    // now, and its policy is not asked.
    if (fleet_.ignores_commands(id)) {
      fleet_.apply(id, {}, std::nullopt);
    } else {
      avs.push_back(sumo::perceive(id));
    }
  }
  const double now = sumo::api().simulation.getTime();
  publish_tick(avs, now);
  // The tick's signals, joined into every AV's own perception while the policies decide: the
  // safety layer (AvFleet) bounds the speed before a red stop line from it, whoever decided the
  // command, as in process.
  const auto spat = lights_.spat(tick_);
  for (auto& a : avs) {
    const auto frame = spat.find(a.intersection_id);
    if (frame != spat.end()) control::join_spat(a.perception, frame->second, a.signal_group, now);
  }
  open_->avs = std::move(avs);
}

// SUMO's state after a step is the next tick's: the tick goes out now, and the policies decide
// while the episode runner does its bookkeeping of the step.
void DdsLockstep::prepare_next_step(double /*time_s*/) { open_tick(); }

void DdsLockstep::before_step(double /*time_s*/) {
  if (!open_ || open_->tick != tick_ || !open_->avs) open_tick();  // the episode's first tick
  std::vector<sumo::LocalPerception>& avs = *open_->avs;
  const auto commands = avs.empty() ? decltype(collect_commands(avs)){} : collect_commands(avs);
  std::size_t fell_back = 0;
  for (auto& a : avs) {
    const auto c = commands.find(a.vehicle_id);
    if (c != commands.end()) {
      ++counts_.applied;
      if (c->second.stale_spat()) ++counts_.stale_spat;
      fleet_.apply(
          a.vehicle_id, a.perception,
          c->second.defer() ? std::nullopt : std::optional<double>(c->second.accel_m_s2()));
      continue;
    }
    ++counts_.missed;
    ++fell_back;
    fleet_.apply(a.vehicle_id, a.perception,
                 fallback_ ? fallback_->acceleration(a.perception) : std::nullopt);
  }
  report_fallback(fell_back, avs.size());
  ++tick_;
  if (config_.realtime_factor > 0.0) {
    static const auto start = std::chrono::steady_clock::now();
    const double now = sumo::api().simulation.getTime();
    const auto due = start + std::chrono::duration<double>(now / config_.realtime_factor);
    std::this_thread::sleep_until(due);
  }
}

}  // namespace eco::simulator
