// The emission monitor's handlers of what it hears: episode events, simulator clocks (with
// their lockstep counts) and vehicle states, fed in sequence to one FleetMonitor with the real
// NeuralMOVES rates, as monitor_node feeds them. The input is a run of records
//   [kind byte][payload length, 2 bytes little-endian][CDR payload]
// where kind picks episode event, clock, vehicle state, or (payload ignored) a wall-clock step
// of 10 ms times the length byte, so silence, grace periods and state expiry are reached too.
// Samples with NaN, huge values, unknown kinds, ticks out of order or for another episode: each
// is taken or rejected with a reason; nothing may crash, hang or throw, and whatever comes out
// (trips, windows, totals) must be finite and not negative.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>

#include "dds_sample_types.hpp"
#include "emissions/fleet_emissions.hpp"
#include "fleet_monitor/dds_convert.hpp"
#include "fleet_monitor/emission_rates.hpp"
#include "fleet_monitor/fleet_monitor.hpp"
#include "fleet_monitor/service_health.hpp"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"

namespace {

using namespace eco::fleet_monitor;
using eco::fuzz::MonitorRecord;

[[noreturn]] void finding(const std::string& what) {
  std::cerr << what << "\n";
  std::abort();
}

void expect_amount(double value, const std::string& what) {
  if (!std::isfinite(value) || value < 0.0) finding(what + " is " + std::to_string(value));
}

// The fleet's emission model is read once: it is the same for every input.
const eco::emissions::FleetEmissions& fleet() {
  static const auto model =
      eco::emissions::FleetEmissions::from_config(ECO_SOURCE_DIR "/configs/emissions/fleet.yaml");
  return model;
}

// A monitor starting on an empty database: no episode to resume.
class NoHistory : public EpisodeHistory {
 public:
  std::optional<EpisodeResume> find(const std::string&) override { return std::nullopt; }
};

void check_output(const MonitorOutput& out) {
  for (const Trip& t : out.trips) {
    expect_amount(t.co2_g, "a trip's CO2");
    expect_amount(t.sumo_co2_g, "a trip's SUMO CO2");
    expect_amount(t.distance_m, "a trip's distance");
    expect_amount(t.stopped_s, "a trip's stopped time");
  }
  for (const auto& report : out.final_reports) {
    for (const auto& [key, totals] : report.totals) {
      expect_amount(totals.co2_g, "a final total of CO2");
      expect_amount(totals.mean_speed_m_s, "a final mean speed");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  RejectionLog log(nullptr);  // rejections are counted; their text is not what is tested here
  NeuralMovesRates rates(fleet(), log);
  NoHistory history;
  FleetMonitor monitor(MonitorTiming{}, rates, history, log);
  HealthWatch watch("emission-monitor", {{"simulator", "clock"}});
  WallTime now{};

  std::size_t at = 0;
  while (at + 3 <= size) {
    const auto kind =
        static_cast<MonitorRecord>(data[at] % static_cast<std::uint8_t>(MonitorRecord::kCount));
    const std::size_t length = data[at + 1] | (static_cast<std::size_t>(data[at + 2]) << 8);
    at += 3;
    const std::size_t take = std::min(length, size - at);
    const std::uint8_t* payload = data + at;
    at += take;
    switch (kind) {
      case MonitorRecord::kEpisodeEvent: {
        eco_msgs::sim::EpisodeEvent e;
        if (!eco::fuzz::deserialize<eco_msgs::sim::EpisodeEventPubSubType>(payload, take, e)) break;
        if (const auto notice = from_dds(e)) monitor.on_episode_event(*notice, now);
        break;
      }
      case MonitorRecord::kClock: {
        eco_msgs::sim::Clock c;
        if (!eco::fuzz::deserialize<eco_msgs::sim::ClockPubSubType>(payload, take, c)) break;
        watch.heard("simulator", 1, now);
        watch.on_clock(lockstep_of(c));
        expect_amount(watch.lockstep().missed_per_tick, "missed commands per tick");
        expect_amount(watch.lockstep().stale_spat_per_tick, "stale-SPaT commands per tick");
        monitor.on_clock(from_dds(c), now);
        break;
      }
      case MonitorRecord::kVehicleState: {
        eco_msgs::v2x::VehicleState s;
        if (!eco::fuzz::deserialize<eco_msgs::v2x::VehicleStatePubSubType>(payload, take, s)) break;
        monitor.on_vehicle_state(from_dds(s), now);
        break;
      }
      case MonitorRecord::kWallStep:
        now += std::chrono::milliseconds(10 * static_cast<long>(length & 0xff));
        break;
      case MonitorRecord::kCount:
        break;
    }
    check_output(monitor.advance(now));
  }
  check_output(monitor.flush(now + std::chrono::hours(1)));
  const MonitorSnapshot snapshot = monitor.snapshot();
  for (const auto& [key, totals] : snapshot.totals) expect_amount(totals.co2_g, "a total of CO2");
  return 0;
}
