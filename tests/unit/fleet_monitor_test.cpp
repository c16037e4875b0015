// The emission monitor's pure parts and its store: trips and totals worked out by hand (with a
// rate model whose numbers are easy to follow), windows, validation, episodes, SQLite.
#include "fleet_monitor/fleet_monitor.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "config/yaml_section.hpp"
#include "emissions/fleet_emissions.hpp"
#include "fleet_monitor/approach.hpp"
#include "fleet_monitor/emission_rates.hpp"
#include "fleet_monitor/emission_store.hpp"
#include "fleet_monitor/fleet_totals.hpp"
#include "fleet_monitor/live_board.hpp"
#include "fleet_monitor/monitor_config.hpp"
#include "fleet_monitor/profile_qos.hpp"
#include "fleet_monitor/rejection_log.hpp"
#include "fleet_monitor/sample_check.hpp"
#include "fleet_monitor/series.hpp"
#include "fleet_monitor/service_health.hpp"
#include "fleet_monitor/tick_assembler.hpp"
#include "fleet_monitor/trip_tracker.hpp"

namespace eco::fleet_monitor {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

constexpr double kDt = 0.5;
const WallTime kT0{};  // wall time is whatever the tests say it is

WallTime at_ms(long ms) { return kT0 + milliseconds(ms); }

fs::path temp_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() /
                   ("eco_fleet_monitor_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// CO2 = 1 + 0.1 × speed g/s: trips can be summed by hand.
double hand_rate(double speed) { return 1.0 + 0.1 * speed; }

class HandRates : public RateModel {
 public:
  void rates(std::span<const VehicleSample> states, std::vector<double>& out, WallTime) override {
    out.clear();
    for (const auto& s : states) out.push_back(hand_rate(s.speed_m_s));
  }
};

class MemoryHistory : public EpisodeHistory {
 public:
  std::optional<EpisodeResume> find(const std::string& id) override {
    const auto it = episodes.find(id);
    if (it == episodes.end()) return std::nullopt;
    return it->second;
  }
  std::map<std::string, EpisodeResume> episodes;
};

VehicleStep step(const std::string& id, VehicleKind kind, const std::string& approach, double speed,
                 double sumo_g_per_s = 2.0) {
  return {id,          kind == VehicleKind::av ? "av" : "human",
          kind,        approach,
          speed,       hand_rate(speed),
          sumo_g_per_s};
}

VehicleSample state(const std::string& id, std::uint64_t tick, double speed,
                    const std::string& lane = "W_in_0", bool av = false) {
  VehicleSample s;
  s.vehicle_id = id;
  s.tick = tick;
  s.time_s = static_cast<double>(tick) * kDt;
  s.vehicle_type = av ? "av" : "human";
  s.is_av = av;
  s.lane_id = lane;
  s.lane_position_m = 10.0;
  s.speed_m_s = speed;
  s.accel_m_s2 = 0.0;
  s.sumo_co2_mg_per_s = 2000.0;
  return s;
}

TickClock clock_of(const std::string& episode, std::uint64_t tick) {
  return {"sim", episode, tick, static_cast<double>(tick) * kDt, kDt};
}

Tick tick_at(std::uint64_t k) { return {k, static_cast<double>(k) * kDt, kDt}; }

// ---------------------------------------------------------------------------------------------
TEST(Approach, EdgeOfTheLaneAndJunctionOfInternalLanes) {
  EXPECT_EQ(approach_of("W_in_0"), "W_in");
  EXPECT_EQ(approach_of("W_in_12"), "W_in");
  EXPECT_EQ(approach_of("edge"), "edge");
  EXPECT_EQ(approach_of(":C_4_0"), ":C");
  EXPECT_EQ(approach_of(":cluster_1_2_7_0"), ":cluster_1_2");
  EXPECT_EQ(approach_of(":C_0"), ":C");
}

// ---------------------------------------------------------------------------------------------
TEST(SampleCheck, AcceptsAPlausibleStateAndRejectsGarbage) {
  EXPECT_FALSE(check(state("v", 3, 12.0)).has_value());
  const auto bad = [](auto mutate) {
    VehicleSample s = state("v", 3, 12.0);
    mutate(s);
    return check(s).has_value();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(bad([](VehicleSample& s) { s.vehicle_id.clear(); }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.lane_id.clear(); }));
  EXPECT_TRUE(bad([&](VehicleSample& s) { s.speed_m_s = nan; }));
  EXPECT_TRUE(bad([&](VehicleSample& s) { s.speed_m_s = inf; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.speed_m_s = -0.5; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.speed_m_s = 300.0; }));
  EXPECT_TRUE(bad([&](VehicleSample& s) { s.accel_m_s2 = nan; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.accel_m_s2 = -80.0; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.sumo_co2_mg_per_s = -1.0; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.sumo_co2_mg_per_s = 5e7; }));
  EXPECT_TRUE(bad([&](VehicleSample& s) { s.time_s = nan; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.time_s = -1.0; }));
  EXPECT_TRUE(bad([&](VehicleSample& s) { s.x_m = inf; }));
  EXPECT_TRUE(bad([](VehicleSample& s) { s.tick = ~0ULL; }));
  // An unknown or empty vehicle type is no reason to reject: it falls back to a class.
  EXPECT_FALSE(bad([](VehicleSample& s) { s.vehicle_type.clear(); }));

  EXPECT_FALSE(check(clock_of("e", 4)).has_value());
  TickClock c = clock_of("", 4);
  EXPECT_TRUE(check(c).has_value());
  c = clock_of("e", 4);
  c.step_s = 0.0;
  EXPECT_TRUE(check(c).has_value());
  c.step_s = nan;
  EXPECT_TRUE(check(c).has_value());
  EpisodeNotice e;
  EXPECT_TRUE(check(e).has_value());  // no id
  e.episode_id = "e";
  EXPECT_FALSE(check(e).has_value());
}

TEST(RejectionLog, CountsEveryRejectionAndPrintsAtMostOncePerInterval) {
  std::ostringstream out;
  RejectionLog log(&out, milliseconds(5000));
  for (int i = 0; i < 50; ++i) log.reject("bad speed", "vehicle v" + std::to_string(i), at_ms(i));
  log.reject("no id", "", at_ms(60));
  EXPECT_EQ(log.total(), 51u);
  EXPECT_EQ(log.count("bad speed"), 50u);
  EXPECT_EQ(log.count("no id"), 1u);
  const auto lines = [&] {
    std::size_t n = 0;
    for (char ch : out.str()) n += ch == '\n';
    return n;
  };
  EXPECT_EQ(lines(), 2u) << out.str();
  log.reject("bad speed", "vehicle late", at_ms(6000));
  EXPECT_EQ(lines(), 3u);
  EXPECT_NE(out.str().find("50 like it since the last warning; 51 so far"), std::string::npos)
      << out.str();
  log.warn("unknown type", "", at_ms(6001));  // warnings are not rejections
  EXPECT_EQ(log.total(), 52u);
}

// ---------------------------------------------------------------------------------------------
// A human on W_in, seen from the episode's first tick at t = 0: speeds 0, 2, 6, 0.05, 0, 4 m/s
// over six 0.5 s steps, gone at the seventh tick.
//   distance = 0.5 × (0 + 2 + 6 + 0.05 + 0 + 4) = 6.025 m
//   CO2      = 0.5 × (1.0 + 1.2 + 1.6 + 1.005 + 1.0 + 1.4) = 3.6025 g
//   SUMO CO2 = 6 steps × 0.5 s × 2 g/s = 6 g
//   stopped below 0.1 m/s at steps 0, 3 and 4: 1.5 s; stops: entering stopped, and 6 → 0.05
//   depart at 0 s, arrival at the end of its last step, 3 s.
TEST(TripTracker, OneTripWorkedOutByHand) {
  TripTracker tracker("ep", true);
  const std::vector<double> speeds{0.0, 2.0, 6.0, 0.05, 0.0, 4.0};
  for (std::uint64_t k = 0; k < speeds.size(); ++k) {
    const std::vector<VehicleStep> steps{step("h1", VehicleKind::human, "W_in", speeds[k])};
    const auto r = tracker.observe(tick_at(k), steps);
    EXPECT_TRUE(r.finished.empty());
  }
  EXPECT_TRUE(tracker.is_open("h1"));
  const auto r = tracker.observe(tick_at(6), {});
  ASSERT_EQ(r.finished.size(), 1u);
  const Trip& t = r.finished[0];
  EXPECT_EQ(t.episode_id, "ep");
  EXPECT_EQ(t.vehicle_id, "h1");
  EXPECT_EQ(t.kind, VehicleKind::human);
  EXPECT_EQ(t.first_edge, "W_in");
  EXPECT_DOUBLE_EQ(t.depart_s, 0.0);
  EXPECT_DOUBLE_EQ(t.arrival_s, 3.0);
  EXPECT_NEAR(t.distance_m, 6.025, 1e-12);
  EXPECT_NEAR(t.co2_g, 3.6025, 1e-12);
  EXPECT_NEAR(t.sumo_co2_g, 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.stopped_s, 1.5);
  EXPECT_EQ(t.stops, 2u);
  EXPECT_FALSE(t.partial);
  EXPECT_EQ(t.end, TripEnd::left_network);
  EXPECT_FALSE(tracker.is_open("h1"));
}

TEST(TripTracker, UnseenStartsArePartial) {
  // From the start but at t > 0 (the simulator publishes after its warm-up): the vehicles of the
  // first tick were driving already; later arrivals are whole trips.
  {
    TripTracker tracker("ep", true);
    const std::vector<VehicleStep> first{step("old", VehicleKind::human, "W_in", 5.0)};
    tracker.observe({50, 25.0, kDt}, first);
    const std::vector<VehicleStep> second{step("old", VehicleKind::human, "W_in", 5.0),
                                          step("new", VehicleKind::av, "W_in", 5.0)};
    tracker.observe({51, 25.5, kDt}, second);
    const auto trips = tracker.observe({52, 26.0, kDt}, {}).finished;
    ASSERT_EQ(trips.size(), 2u);
    EXPECT_EQ(trips[0].vehicle_id, "new");
    EXPECT_FALSE(trips[0].partial);
    EXPECT_DOUBLE_EQ(trips[0].depart_s, 25.5);
    EXPECT_EQ(trips[1].vehicle_id, "old");
    EXPECT_TRUE(trips[1].partial);
  }
  // A late join (or a restart): the first two ticks settle, the third one's newcomers are whole.
  {
    TripTracker tracker("ep", false);
    tracker.observe(tick_at(10), std::vector<VehicleStep>{step("a", VehicleKind::human, "W", 1)});
    tracker.observe(tick_at(11), std::vector<VehicleStep>{step("a", VehicleKind::human, "W", 1),
                                                          step("b", VehicleKind::human, "W", 1)});
    tracker.observe(tick_at(12), std::vector<VehicleStep>{step("a", VehicleKind::human, "W", 1),
                                                          step("b", VehicleKind::human, "W", 1),
                                                          step("c", VehicleKind::human, "W", 1)});
    const auto trips = tracker.observe(tick_at(13), {}).finished;
    ASSERT_EQ(trips.size(), 3u);
    EXPECT_TRUE(trips[0].partial);   // a
    EXPECT_TRUE(trips[1].partial);   // b: maybe missed in the first tick
    EXPECT_FALSE(trips[2].partial);  // c
  }
}

TEST(TripTracker, CloseAllEndsOpenTripsAsPartialAndRecordedVehiclesStartNoSecondTrip) {
  TripTracker tracker("ep", true);
  tracker.mark_recorded({"done"});
  const std::vector<VehicleStep> steps{step("x", VehicleKind::av, "E_in", 10.0),
                                       step("done", VehicleKind::human, "W_in", 3.0)};
  const auto r = tracker.observe(tick_at(0), steps);
  ASSERT_EQ(r.reappeared.size(), 1u);
  EXPECT_EQ(r.reappeared[0], "done");
  EXPECT_EQ(tracker.open_trips(), 1u);
  const auto closed = tracker.close_all(TripEnd::episode_end);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].vehicle_id, "x");
  EXPECT_TRUE(closed[0].partial);
  EXPECT_EQ(closed[0].end, TripEnd::episode_end);
  EXPECT_DOUBLE_EQ(closed[0].distance_m, 5.0);
  EXPECT_DOUBLE_EQ(closed[0].arrival_s, 0.5);
  EXPECT_EQ(tracker.open_trips(), 0u);
}

TEST(TripTracker, ARejectedStateKeepsTheTripOpenButMakesItPartial) {
  TripTracker tracker("ep", true);
  const auto v = [](double speed) {
    return std::vector<VehicleStep>{step("v", VehicleKind::human, "W_in", speed)};
  };
  const std::vector<std::string> bad_v{"v"};
  tracker.observe(tick_at(0), v(10.0));
  tracker.observe(tick_at(1), v(10.0));
  EXPECT_TRUE(tracker.observe(tick_at(2), {}, bad_v).finished.empty());  // still there
  tracker.observe(tick_at(3), v(10.0));
  // v leaves; a vehicle whose first state is rejected starts one tick late: partial too.
  const std::vector<std::string> bad_n{"n"};
  const auto r4 = tracker.observe(tick_at(4), {}, bad_n);
  ASSERT_EQ(r4.finished.size(), 1u);
  const Trip& t = r4.finished[0];
  EXPECT_EQ(t.vehicle_id, "v");
  EXPECT_TRUE(t.partial);
  EXPECT_EQ(t.end, TripEnd::left_network);
  EXPECT_DOUBLE_EQ(t.distance_m, 15.0);  // three measured steps of four
  EXPECT_DOUBLE_EQ(t.arrival_s, 2.0);
  tracker.observe(tick_at(5), std::vector<VehicleStep>{step("n", VehicleKind::human, "W_in", 1.0)});
  const auto r6 = tracker.observe(tick_at(6), {});
  ASSERT_EQ(r6.finished.size(), 1u);
  EXPECT_TRUE(r6.finished[0].partial);
}

// ---------------------------------------------------------------------------------------------
TEST(FleetTotals, PerClassPerApproachAndFleet) {
  FleetTotals totals;
  // Tick 0: a human at 10 m/s on W_in (2 g/s), an AV at 0 on the junction (1 g/s).
  const std::vector<VehicleStep> t0{step("h", VehicleKind::human, "W_in", 10.0, 3.0),
                                    step("a", VehicleKind::av, ":C", 0.0, 1.0)};
  totals.observe(tick_at(0), t0);
  // Tick 1: the AV alone, at 20 m/s on W_in (3 g/s).
  const std::vector<VehicleStep> t1{step("a", VehicleKind::av, "W_in", 20.0, 1.0)};
  totals.observe(tick_at(1), t1);

  const GroupTotals& all = totals.group(fleet_group());
  EXPECT_DOUBLE_EQ(all.co2_g, 0.5 * (2.0 + 1.0) + 0.5 * 3.0);
  EXPECT_DOUBLE_EQ(all.sumo_co2_g, 0.5 * (3.0 + 1.0) + 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(all.co2_rate_g_per_s, 3.0);  // the last tick
  EXPECT_EQ(all.vehicles_in_network, 1u);
  EXPECT_DOUBLE_EQ(all.mean_speed_m_s, 20.0);

  const GroupTotals& human = totals.group(class_group(VehicleKind::human));
  EXPECT_DOUBLE_EQ(human.co2_g, 1.0);
  EXPECT_DOUBLE_EQ(human.co2_rate_g_per_s, 0.0);
  EXPECT_EQ(human.vehicles_in_network, 0u);
  EXPECT_DOUBLE_EQ(human.mean_speed_m_s, 0.0);
  const GroupTotals& av = totals.group(class_group(VehicleKind::av));
  EXPECT_DOUBLE_EQ(av.co2_g, 0.5 + 1.5);

  EXPECT_DOUBLE_EQ(totals.group(approach_group("W_in")).co2_g, 1.0 + 1.5);
  EXPECT_DOUBLE_EQ(totals.group(approach_group(":C")).co2_g, 0.5);
  EXPECT_EQ(totals.group(approach_group(":C")).vehicles_in_network, 0u);

  Trip trip;
  trip.kind = VehicleKind::human;
  trip.first_edge = "W_in";
  totals.count_finished(trip);
  trip.end = TripEnd::episode_end;  // truncated trips are not finished
  totals.count_finished(trip);
  EXPECT_EQ(totals.group(fleet_group()).vehicles_finished, 1u);
  EXPECT_EQ(totals.group(class_group(VehicleKind::human)).vehicles_finished, 1u);
  EXPECT_EQ(totals.group(class_group(VehicleKind::av)).vehicles_finished, 0u);
  EXPECT_EQ(totals.group(approach_group("W_in")).vehicles_finished, 1u);
}

TEST(WindowAccumulator, RollsOverOnSimulatedTimeAndClosesTheLastAtTheEnd) {
  WindowAccumulator windows("ep", 1.0);  // two ticks per window
  const auto human = [](double v) {
    return std::vector<VehicleStep>{step("h", VehicleKind::human, "W_in", v)};
  };
  EXPECT_FALSE(windows.observe(tick_at(0), human(0.0), false));
  EXPECT_FALSE(windows.observe(tick_at(1), human(10.0), false));
  auto w0 = windows.observe(tick_at(2), human(10.0), false);
  ASSERT_TRUE(w0);
  EXPECT_EQ(w0->index, 0u);
  EXPECT_DOUBLE_EQ(w0->start_s, 0.0);
  EXPECT_DOUBLE_EQ(w0->end_s, 1.0);
  EXPECT_DOUBLE_EQ(w0->observed_s, 1.0);
  EXPECT_FALSE(w0->partial);
  const GroupTotals& g = w0->groups.at(fleet_group());
  EXPECT_DOUBLE_EQ(g.co2_g, 0.5 * 1.0 + 0.5 * 2.0);
  EXPECT_DOUBLE_EQ(g.co2_rate_g_per_s, 1.5);  // mean over the window
  EXPECT_EQ(g.vehicles_in_network, 1u);       // distinct vehicles seen
  EXPECT_DOUBLE_EQ(g.mean_speed_m_s, 5.0);
  EXPECT_EQ(w0->groups.at(class_group(VehicleKind::av)).vehicles_in_network, 0u);

  // A trip ending in window 1, then a skipped tick (4): window 2 is partial.
  Trip trip;
  trip.first_edge = "W_in";
  windows.count_finished(trip);
  auto w1 = windows.observe(tick_at(5), {}, true);
  ASSERT_TRUE(w1);
  EXPECT_EQ(w1->index, 1u);
  EXPECT_FALSE(w1->partial);
  EXPECT_DOUBLE_EQ(w1->observed_s, 0.5);
  EXPECT_EQ(w1->groups.at(fleet_group()).vehicles_finished, 1u);
  auto w2 = windows.close();
  ASSERT_TRUE(w2);
  EXPECT_EQ(w2->index, 2u);
  EXPECT_TRUE(w2->partial);
  EXPECT_DOUBLE_EQ(w2->end_s, 3.0);  // the end of its last step
  EXPECT_FALSE(windows.close());
}

// ---------------------------------------------------------------------------------------------
TEST(TickAssembler, ATickIsCompleteWhenLaterDataArrivesOrTheGracePassed) {
  TickAssembler a;
  const milliseconds grace(20);
  const milliseconds repair(500);
  EXPECT_FALSE(a.add_state(state("v", 0, 1.0), at_ms(0)));
  EXPECT_TRUE(a.add_state(state("v", 0, 1.0), at_ms(0)));  // a vehicle twice in a tick
  a.add_clock(clock_of("e", 0), at_ms(1));
  EXPECT_FALSE(a.next(at_ms(5), grace, repair));
  auto r = a.next(at_ms(25), grace, repair);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->states.size(), 1u);
  EXPECT_TRUE(r->stale.empty());

  // States of tick 2 with no clock for ticks 1 and 2: tick 3's clock waits repair_wait for the
  // skipped ones, then closes 3; 2 is stale.
  EXPECT_FALSE(a.add_state(state("v", 2, 1.0), at_ms(30)));
  EXPECT_FALSE(a.add_state(state("v", 3, 1.0), at_ms(31)));
  a.add_clock(clock_of("e", 3), at_ms(32));
  EXPECT_FALSE(a.add_state(state("v", 4, 1.0), at_ms(33)));  // later data: no grace needed
  EXPECT_FALSE(a.next(at_ms(33), grace, repair));            // but ticks 1 and 2 were skipped
  r = a.next(at_ms(532), grace, repair);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->clock.tick, 3u);
  EXPECT_EQ(r->states.size(), 1u);
  EXPECT_EQ(r->stale.size(), 1u);
  EXPECT_EQ(a.pending_states(), 1u);
  EXPECT_EQ(a.expire(at_ms(2000), milliseconds(1000)).size(), 1u);
  EXPECT_EQ(a.pending_states(), 0u);
}

// A state lost and repaired arrives after its tick's clock and after the next tick's data: a
// clock that says how many states its tick has waits for it (and not beyond repair_wait).
TEST(TickAssembler, AClockThatCountsItsStatesWaitsForARepairedOne) {
  TickAssembler a;
  const milliseconds grace(20);
  const milliseconds repair(500);
  TickClock c0 = clock_of("e", 0);
  c0.vehicle_states = 2;
  EXPECT_FALSE(a.add_state(state("v", 0, 1.0), at_ms(0)));
  a.add_clock(c0, at_ms(1));
  EXPECT_FALSE(a.add_state(state("v", 1, 1.0), at_ms(2)));  // later data: not enough here
  EXPECT_FALSE(a.next(at_ms(100), grace, repair));
  EXPECT_FALSE(a.add_state(state("w", 0, 1.0), at_ms(150)));  // the repair
  auto r = a.next(at_ms(150), grace, repair);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->states.size(), 2u);
  EXPECT_TRUE(r->stale.empty());

  // A state that never comes: the tick goes after repair_wait with what it has; a rejected
  // state counts as in.
  TickClock c1 = clock_of("e", 1);
  c1.vehicle_states = 3;
  a.add_unmeasured("x", 1, at_ms(160));
  a.add_clock(c1, at_ms(160));
  EXPECT_FALSE(a.next(at_ms(600), grace, repair));
  r = a.next(at_ms(660), grace, repair);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->states.size(), 1u);
  EXPECT_EQ(r->unmeasured, std::vector<std::string>{"x"});

  // Tick 2's clock lost and repaired after tick 3's: both come out, in tick order.
  a.add_clock(clock_of("e", 3), at_ms(700));
  EXPECT_FALSE(a.add_state(state("v", 2, 1.0), at_ms(700)));
  EXPECT_FALSE(a.next(at_ms(710), grace, repair));  // tick 2 is skipped
  a.add_clock(clock_of("e", 2), at_ms(720));
  r = a.next(at_ms(720), grace, repair);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->clock.tick, 2u);
  EXPECT_EQ(r->states.size(), 1u);
  r = a.next(at_ms(760), grace, repair);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->clock.tick, 3u);
}

// ---------------------------------------------------------------------------------------------
// The whole monitor logic over a short episode, with the hand rates.
struct MonitorFixture : ::testing::Test {
  HandRates rates;
  MemoryHistory history;
  std::ostringstream warnings;
  RejectionLog log{&warnings};
  MonitorTiming timing = [] {
    MonitorTiming t;
    t.window_s = 1.0;
    t.silence_timeout = milliseconds(10'000);
    return t;
  }();
  FleetMonitor monitor{timing, rates, history, log};
  long now_ms = 0;
  MonitorOutput out;

  WallTime now() const { return at_ms(now_ms); }
  // One tick published the simulator's way (states, then the clock) and processed.
  void tick(const std::string& episode, std::uint64_t k, const std::vector<VehicleSample>& states) {
    for (const auto& s : states) monitor.on_vehicle_state(s, now());
    monitor.on_clock(clock_of(episode, k), now());
    now_ms += 100;
    out.append(monitor.advance(now()));
  }
  void event(const std::string& episode, EpisodeEventKind kind, std::uint64_t tick = 0) {
    EpisodeNotice e;
    e.episode_id = episode;
    e.kind = kind;
    e.scenario_id = "a0001-p20";
    e.seed = 7;
    e.tick = tick;
    monitor.on_episode_event(e, now());
  }
  const Trip* trip(const std::string& id) const {
    for (const auto& t : out.trips) {
      if (t.vehicle_id == id) return &t;
    }
    return nullptr;
  }
};

TEST_F(MonitorFixture, EpisodeOfTwoVehiclesWorkedOutByHand) {
  event("ep", EpisodeEventKind::started);
  const std::vector<double> h1{0.0, 2.0, 6.0, 0.05, 0.0, 4.0};  // the hand-worked trip above
  const std::vector<std::string> a1_lanes{"", "", "E_in_1", "E_in_1", ":C_3_0", "N_out_0"};
  for (std::uint64_t k = 0; k <= 6; ++k) {
    std::vector<VehicleSample> states;
    if (k < h1.size()) states.push_back(state("h1", k, h1[k]));
    if (k >= 2 && k < a1_lanes.size()) states.push_back(state("a1", k, 10.0, a1_lanes[k], true));
    if (k == 6) states.push_back(state("a1", k, 10.0, "N_out_0", true));
    tick("ep", k, states);
  }
  // h1 left at tick 6; a1 still drives when the episode ends.
  ASSERT_NE(trip("h1"), nullptr);
  EXPECT_NEAR(trip("h1")->co2_g, 3.6025, 1e-12);
  EXPECT_NEAR(trip("h1")->distance_m, 6.025, 1e-12);
  EXPECT_EQ(trip("h1")->stops, 2u);
  EXPECT_FALSE(trip("h1")->partial);
  EXPECT_EQ(trip("a1"), nullptr);
  EXPECT_TRUE(out.final_reports.empty());

  event("ep", EpisodeEventKind::finished);
  now_ms += 600;  // past the finish grace: the event carries no tick
  out.append(monitor.advance(now()));
  ASSERT_NE(trip("a1"), nullptr);
  const Trip& a1 = *trip("a1");
  EXPECT_TRUE(a1.partial);
  EXPECT_EQ(a1.end, TripEnd::episode_end);
  EXPECT_EQ(a1.kind, VehicleKind::av);
  EXPECT_EQ(a1.first_edge, "E_in");
  EXPECT_DOUBLE_EQ(a1.depart_s, 1.0);
  EXPECT_DOUBLE_EQ(a1.arrival_s, 3.5);
  EXPECT_DOUBLE_EQ(a1.distance_m, 25.0);
  EXPECT_DOUBLE_EQ(a1.co2_g, 5 * 0.5 * 2.0);
  EXPECT_EQ(a1.stops, 0u);

  ASSERT_EQ(out.final_reports.size(), 1u);
  const MonitorSnapshot& r = out.final_reports[0];
  EXPECT_EQ(r.episode_id, "ep");
  EXPECT_EQ(r.scenario_id, "a0001-p20");
  EXPECT_FALSE(r.episode_open);
  EXPECT_EQ(r.tick, 6u);
  EXPECT_EQ(r.trips_recorded, 2u);
  EXPECT_EQ(r.partial_trips, 1u);
  EXPECT_NEAR(r.totals.at(fleet_group()).co2_g, 3.6025 + 5.0, 1e-12);
  EXPECT_NEAR(r.totals.at(class_group(VehicleKind::human)).co2_g, 3.6025, 1e-12);
  EXPECT_NEAR(r.totals.at(class_group(VehicleKind::av)).co2_g, 5.0, 1e-12);
  EXPECT_EQ(r.totals.at(fleet_group()).vehicles_finished, 1u);
  EXPECT_NEAR(r.totals.at(approach_group("W_in")).co2_g, 3.6025, 1e-12);
  EXPECT_DOUBLE_EQ(r.totals.at(approach_group("E_in")).co2_g, 2.0);
  EXPECT_DOUBLE_EQ(r.totals.at(approach_group(":C")).co2_g, 1.0);
  EXPECT_DOUBLE_EQ(r.totals.at(approach_group("N_out")).co2_g, 2.0);

  // Windows of 1 s: [0,1) [1,2) [2,3) closed by rollover, [3,3.5) at the end.
  ASSERT_EQ(out.windows.size(), 4u);
  EXPECT_NEAR(out.windows[0].groups.at(fleet_group()).co2_g, 0.5 * (1.0 + 1.2), 1e-12);
  EXPECT_NEAR(out.windows[1].groups.at(fleet_group()).co2_g, 0.5 * (1.6 + 1.005) + 2 * 0.5 * 2.0,
              1e-12);
  EXPECT_DOUBLE_EQ(out.windows[3].start_s, 3.0);
  EXPECT_DOUBLE_EQ(out.windows[3].end_s, 3.5);
  EXPECT_EQ(out.windows[3].groups.at(fleet_group()).vehicles_finished, 1u);  // h1, at 3.0
  for (const auto& w : out.windows) EXPECT_FALSE(w.partial);
  ASSERT_FALSE(out.progress.empty());
  EXPECT_EQ(out.progress.back().record.status, EpisodeStatus::finished);
  EXPECT_TRUE(out.progress.front().record.observed_from_start);
  EXPECT_EQ(log.total(), 0u) << warnings.str();

  // The episode is over: its samples are refused from now on.
  tick("ep", 7, {state("late", 7, 1.0)});
  EXPECT_EQ(log.count("clock of an episode that has ended"), 1u);
  EXPECT_EQ(log.count("vehicle state of an episode that has ended"), 1u);
}

TEST_F(MonitorFixture, BadSamplesAreCountedAndNeverReachTheTotals) {
  event("ep", EpisodeEventKind::started);
  VehicleSample nan_speed = state("x", 0, std::numeric_limits<double>::quiet_NaN());
  VehicleSample negative = state("y", 0, -3.0);
  VehicleSample no_id = state("", 0, 3.0);
  VehicleSample wrong_time = state("z", 0, 3.0);
  wrong_time.time_s = 99.0;
  tick("ep", 0, {state("v", 0, 10.0), state("v", 0, 12.0), nan_speed, negative, no_id, wrong_time});
  tick("ep", 1, {state("v", 1, 10.0)});
  // A repeated clock and one going back, with a state of a closed tick.
  monitor.on_vehicle_state(state("v", 0, 10.0), now());
  monitor.on_clock(clock_of("ep", 1), now());
  monitor.on_clock(clock_of("ep", 0), now());
  now_ms += 100;
  out.append(monitor.advance(now()));
  tick("ep", 2, {state("v", 2, 10.0)});

  EXPECT_EQ(log.count("duplicate vehicle state in a tick"), 1u);
  EXPECT_EQ(log.count("vehicle state with a non-finite speed"), 1u);
  EXPECT_EQ(log.count("vehicle state with a negative speed"), 1u);
  EXPECT_EQ(log.count("vehicle state without vehicle_id"), 1u);
  EXPECT_EQ(log.count("vehicle state whose time_s disagrees with its tick's clock"), 1u);
  EXPECT_EQ(log.count("clock of a tick already closed (duplicate or out of order)"), 2u);
  EXPECT_EQ(log.count("vehicle state arrived after its tick was closed"), 1u);
  EXPECT_EQ(log.total(), 8u);
  const MonitorSnapshot s = monitor.snapshot();
  EXPECT_EQ(s.samples_rejected, 8u);
  EXPECT_EQ(s.tick, 2u);
  // Only v, at 10 m/s (2 g/s), three steps.
  EXPECT_DOUBLE_EQ(s.totals.at(fleet_group()).co2_g, 3 * 0.5 * 2.0);
  EXPECT_EQ(s.totals.at(fleet_group()).vehicles_in_network, 1u);
}

TEST_F(MonitorFixture, SilenceClosesTheEpisodeAndTheNextOneIsPickedUp) {
  event("ep1", EpisodeEventKind::started);
  tick("ep1", 0, {});
  tick("ep1", 1, {state("v", 1, 10.0)});
  now_ms += 10'500;  // the simulator died
  out.append(monitor.advance(now()));
  ASSERT_NE(trip("v"), nullptr);
  EXPECT_TRUE(trip("v")->partial);
  EXPECT_EQ(trip("v")->end, TripEnd::silence);
  EXPECT_EQ(out.progress.back().record.status, EpisodeStatus::lost);
  ASSERT_EQ(out.final_reports.size(), 1u);
  EXPECT_FALSE(monitor.snapshot().episode_open);

  // A restarted simulator: a new episode, seen from its start.
  event("ep2", EpisodeEventKind::started);
  tick("ep2", 0, {});
  tick("ep2", 1, {state("w", 1, 10.0)});
  tick("ep2", 2, {});
  EXPECT_EQ(monitor.snapshot().episode_id, "ep2");
  EXPECT_TRUE(monitor.snapshot().episode_open);
  ASSERT_NE(trip("w"), nullptr);
  EXPECT_FALSE(trip("w")->partial);
}

TEST_F(MonitorFixture, AClockOfANewEpisodeSupersedesTheOpenOne) {
  tick("ep1", 0, {});
  tick("ep1", 1, {state("v", 1, 10.0)});
  tick("ep2", 0, {state("w", 0, 10.0)});
  ASSERT_NE(trip("v"), nullptr);
  EXPECT_EQ(trip("v")->end, TripEnd::superseded);
  EXPECT_TRUE(trip("v")->partial);
  EXPECT_EQ(out.final_reports.size(), 1u);
  EXPECT_EQ(out.final_reports[0].episode_id, "ep1");
  EXPECT_EQ(monitor.snapshot().episode_id, "ep2");
  EXPECT_EQ(monitor.snapshot().totals.at(fleet_group()).vehicles_in_network, 1u);
}

TEST_F(MonitorFixture, ARestartResumesFromTheHistory) {
  EpisodeResume prior;
  prior.record.episode_id = "ep";
  prior.record.scenario_id = "s";
  prior.record.observed_from_start = true;
  prior.record.last_tick = 40;
  prior.recorded_vehicles = {"gone"};
  prior.totals[fleet_group()].co2_g = 100.0;
  prior.totals[fleet_group()].vehicles_finished = 1;
  history.episodes["ep"] = prior;
  event("ep", EpisodeEventKind::started);
  tick("ep", 50, {state("driving", 50, 10.0)});
  tick("ep", 51, {state("driving", 51, 10.0), state("gone", 51, 10.0)});
  tick("ep", 52, {state("new", 52, 10.0)});
  tick("ep", 53, {});
  ASSERT_NE(trip("driving"), nullptr);
  EXPECT_TRUE(trip("driving")->partial);
  ASSERT_NE(trip("new"), nullptr);
  EXPECT_FALSE(trip("new")->partial);
  EXPECT_EQ(trip("gone"), nullptr);  // recorded before: no second trip
  const MonitorSnapshot s = monitor.snapshot();
  EXPECT_DOUBLE_EQ(s.totals.at(fleet_group()).co2_g, 100.0 + 4 * 0.5 * 2.0);
  EXPECT_EQ(s.totals.at(fleet_group()).vehicles_finished, 3u);
  EXPECT_EQ(out.progress.front().record.resumptions, 1u);
  ASSERT_FALSE(out.windows.empty());
  EXPECT_TRUE(out.windows.front().partial);  // the window the restart fell into

  // An episode that ended while the monitor was away is refused.
  EpisodeResume ended;
  ended.record.episode_id = "old";
  ended.record.status = EpisodeStatus::finished;
  history.episodes["old"] = ended;
  tick("old", 3, {});
  EXPECT_EQ(log.count("clock of an episode that has ended"), 1u);
  // And the end of an episode nobody watched is passed on for its row.
  event("older", EpisodeEventKind::aborted);
  out.append(monitor.advance(now()));
  ASSERT_EQ(out.ended_unobserved.size(), 1u);
  EXPECT_EQ(out.ended_unobserved[0].first, "older");
  EXPECT_EQ(out.ended_unobserved[0].second, EpisodeStatus::aborted);
}

// ---------------------------------------------------------------------------------------------
fs::path write_fleet(const fs::path& dir, const std::string& body) {
  const fs::path file = dir / "fleet.yaml";
  std::ofstream(file) << body << "model_dir: " << ECO_NEURALMOVES_DIR << "\n";
  return file;
}

TEST(NeuralMovesRates, UnknownTypesFallBackToTheDefaultClass) {
  const auto dir = temp_dir("rates");
  const auto fleet = emissions::FleetEmissions::from_config(write_fleet(
      dir,
      "default: passenger_car:gasoline:2015\nvehicle_types:\n  bus: transit_bus:diesel:2015\n"));
  std::ostringstream warnings;
  RejectionLog log(&warnings);
  NeuralMovesRates rates(fleet, log);
  VehicleSample car = state("c", 0, 12.0);
  car.vehicle_type = "mystery";
  VehicleSample bus = state("b", 0, 12.0);
  bus.vehicle_type = "bus";
  VehicleSample car2 = car;
  car2.vehicle_type = "human";  // unlisted too
  const std::vector<VehicleSample> states{car, bus, car2};
  std::vector<double> out;
  rates.rates(states, out, kT0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_GT(out[0], 0.0);
  EXPECT_EQ(out[0], out[2]);        // same class, same motion
  EXPECT_GT(out[1], 2.0 * out[0]);  // a diesel bus emits far more than a car
  // Each unknown type is named once.
  rates.rates(states, out, kT0 + std::chrono::hours(1));
  EXPECT_NE(warnings.str().find("'mystery' is not in the fleet file"), std::string::npos);
  EXPECT_EQ(warnings.str().find("'mystery'", warnings.str().find("'mystery'") + 1),
            std::string::npos);
  EXPECT_EQ(log.total(), 0u);

  // Without a default the first listed class is used, with a warning saying so.
  const auto strict = emissions::FleetEmissions::from_config(
      write_fleet(dir, "vehicle_types:\n  bus: transit_bus:diesel:2015\n"));
  std::ostringstream strict_warnings;
  RejectionLog strict_log(&strict_warnings);
  NeuralMovesRates strict_rates(strict, strict_log);
  rates.rates(std::vector<VehicleSample>{bus}, out, kT0);
  const double bus_rate = out[0];
  strict_rates.rates(std::vector<VehicleSample>{car}, out, kT0);
  EXPECT_EQ(out[0], bus_rate);
  EXPECT_NE(strict_warnings.str().find("has no default"), std::string::npos)
      << strict_warnings.str();
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
Trip sample_trip(const std::string& episode, const std::string& vehicle, bool partial = false) {
  Trip t;
  t.episode_id = episode;
  t.vehicle_id = vehicle;
  t.vehicle_type = "human";
  t.kind = VehicleKind::human;
  t.first_edge = "W_in";
  t.depart_s = 30.0;
  t.arrival_s = 61.5;
  t.distance_m = 295.0;
  t.co2_g = 52.25;
  t.sumo_co2_g = 60.5;
  t.stopped_s = 4.0;
  t.stops = 1;
  t.partial = partial;
  return t;
}

MonitorOutput episode_output(const std::string& episode, EpisodeStatus status) {
  MonitorOutput out;
  EpisodeProgress p;
  p.record.episode_id = episode;
  p.record.scenario_id = "a0001-p20";
  p.record.seed = 3;
  p.record.status = status;
  p.record.observed_from_start = true;
  p.record.last_tick = 123;
  p.record.last_time_s = 61.5;
  p.totals = FleetTotals().totals();
  p.totals[fleet_group()].co2_g = 77.0;
  p.totals[approach_group("W_in")].co2_g = 70.0;
  out.progress.push_back(p);
  return out;
}

TEST(EmissionStore, CreatesTheSchemaInWalModeAndReopensIt) {
  const auto dir = temp_dir("store_create");
  const auto file = dir / "m.sqlite";
  {
    EmissionStore store(file);
    EXPECT_EQ(store.schema_version(), EmissionStore::kSchemaVersion);
    EXPECT_EQ(store.pragma("journal_mode"), "wal");
    EXPECT_EQ(store.pragma("synchronous"), "1");  // NORMAL
    EXPECT_EQ(store.pragma("foreign_keys"), "1");
    const auto run = store.begin_run({"m", "fleet.yaml", 60.0});
    MonitorOutput out = episode_output("ep", EpisodeStatus::running);
    out.trips.push_back(sample_trip("ep", "v1"));
    out.trips.push_back(sample_trip("ep", "v2", true));
    ClosedWindow w;
    w.episode_id = "ep";
    w.index = 0;
    w.end_s = 60.0;
    w.observed_s = 60.0;
    w.groups = FleetTotals().totals();
    w.groups[fleet_group()].co2_g = 11.0;
    out.windows.push_back(w);
    const auto result = store.write(out, run);
    EXPECT_EQ(result.trips_inserted, 2u);
    EXPECT_TRUE(result.duplicate_trips.empty());
    store.end_run(run);
  }
  {
    EmissionStore store(file, {Synchronous::full, false});
    EXPECT_EQ(store.pragma("synchronous"), "2");  // FULL
    const auto trips = store.trips("ep");
    ASSERT_EQ(trips.size(), 2u);
    EXPECT_EQ(trips[0], sample_trip("ep", "v1"));
    EXPECT_EQ(trips[1], sample_trip("ep", "v2", true));
    const auto episode = store.episode("ep");
    ASSERT_TRUE(episode);
    EXPECT_EQ(episode->scenario_id, "a0001-p20");
    EXPECT_EQ(episode->seed, 3);
    EXPECT_EQ(episode->last_tick, 123u);
    EXPECT_DOUBLE_EQ(store.totals("ep").at(approach_group("W_in")).co2_g, 70.0);
    const auto windows = store.windows("ep");
    ASSERT_EQ(windows.size(), 3u);  // class/av, class/human, fleet/all
    EXPECT_EQ(windows[2].group, fleet_group());
    EXPECT_DOUBLE_EQ(windows[2].totals.co2_g, 11.0);
    EXPECT_DOUBLE_EQ(windows[0].totals.co2_g, 0.0);
  }
  // Straight from sqlite: the tables the README names.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "SELECT count(*) FROM sqlite_master WHERE type='table' AND name IN "
                               "('schema_version','runs','episodes','episode_totals','trips',"
                               "'windows')",
                               -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 6);
  sqlite3_finalize(st);
  sqlite3_close(db);
  fs::remove_all(dir);
}

TEST(EmissionStore, ATripIsStoredOnceAndTheFirstRecordWins) {
  const auto dir = temp_dir("store_unique");
  EmissionStore store(dir / "m.sqlite");
  const auto run = store.begin_run({"m", "fleet.yaml", 60.0});
  MonitorOutput first = episode_output("ep", EpisodeStatus::running);
  first.trips.push_back(sample_trip("ep", "v1"));
  store.write(first, run);
  MonitorOutput again = episode_output("ep", EpisodeStatus::running);
  Trip changed = sample_trip("ep", "v1", true);
  changed.co2_g = 1.0;
  again.trips.push_back(changed);
  again.trips.push_back(sample_trip("ep", "v2"));
  again.trips.push_back(sample_trip("other", "v1"));  // same vehicle id, another episode
  MonitorOutput other = episode_output("other", EpisodeStatus::running);
  other.append(std::move(again));
  const auto result = store.write(other, run);
  EXPECT_EQ(result.trips_inserted, 2u);
  ASSERT_EQ(result.duplicate_trips.size(), 1u);
  EXPECT_EQ(result.duplicate_trips[0].vehicle_id, "v1");
  const auto trips = store.trips("ep");
  ASSERT_EQ(trips.size(), 2u);
  EXPECT_EQ(trips[0], sample_trip("ep", "v1"));
  EXPECT_EQ(store.trips("other").size(), 1u);
  fs::remove_all(dir);
}

TEST(EmissionStore, ABatchIsAllOrNothing) {
  const auto dir = temp_dir("store_atomic");
  EmissionStore store(dir / "m.sqlite");
  const auto run = store.begin_run({"m", "fleet.yaml", 60.0});
  // A trip of an episode without a row breaks the foreign key: nothing of the batch is kept.
  MonitorOutput bad = episode_output("ep", EpisodeStatus::running);
  bad.trips.push_back(sample_trip("ep", "v1"));
  bad.trips.push_back(sample_trip("nowhere", "v2"));
  EXPECT_THROW(store.write(bad, run), StoreError);
  EXPECT_FALSE(store.episode("ep"));
  EXPECT_TRUE(store.trips("ep").empty());
  fs::remove_all(dir);
}

TEST(EmissionStore, ResumeDataForARestartedMonitor) {
  const auto dir = temp_dir("store_resume");
  const auto file = dir / "m.sqlite";
  {
    EmissionStore store(file);
    const auto run = store.begin_run({"m", "fleet.yaml", 60.0});
    MonitorOutput out = episode_output("ep", EpisodeStatus::running);
    out.trips.push_back(sample_trip("ep", "v1"));
    out.trips.push_back(sample_trip("ep", "v2", true));
    Trip truncated = sample_trip("ep", "v3", true);
    truncated.end = TripEnd::silence;
    out.trips.push_back(truncated);
    store.write(out, run);
  }  // no end_run: the monitor was killed
  EmissionStore store(file);
  EXPECT_FALSE(store.find("unknown"));
  const auto resume = store.find("ep");
  ASSERT_TRUE(resume);
  EXPECT_EQ(resume->record.status, EpisodeStatus::running);
  EXPECT_EQ(resume->recorded_vehicles, (std::vector<std::string>{"v1", "v2", "v3"}));
  EXPECT_EQ(resume->partial_trips, 2u);
  EXPECT_DOUBLE_EQ(resume->totals.at(fleet_group()).co2_g, 77.0);
  // Left the network: v1 and v2, not the truncated v3.
  EXPECT_EQ(resume->totals.at(fleet_group()).vehicles_finished, 2u);
  EXPECT_EQ(resume->totals.at(class_group(VehicleKind::human)).vehicles_finished, 2u);
  EXPECT_EQ(resume->totals.at(approach_group("W_in")).vehicles_finished, 2u);

  // Episodes that ended unobserved are finished; ended ones keep their status.
  const auto run = store.begin_run({"m", "fleet.yaml", 60.0});
  MonitorOutput end;
  end.ended_unobserved.emplace_back("ep", EpisodeStatus::aborted);
  store.write(end, run);
  EXPECT_EQ(store.episode("ep")->status, EpisodeStatus::aborted);
  end.ended_unobserved[0].second = EpisodeStatus::finished;
  store.write(end, run);
  EXPECT_EQ(store.episode("ep")->status, EpisodeStatus::aborted);
  // A later resumption counts, and the first run's facts stay.
  MonitorOutput resumed = episode_output("ep", EpisodeStatus::running);
  resumed.progress[0].record.resumptions = 1;
  resumed.progress[0].record.observed_from_start = false;
  resumed.progress[0].record.scenario_id = "";
  store.write(resumed, run);
  EXPECT_EQ(store.episode("ep")->resumptions, 1u);
  EXPECT_TRUE(store.episode("ep")->observed_from_start);
  EXPECT_EQ(store.episode("ep")->scenario_id, "a0001-p20");
  fs::remove_all(dir);
}

TEST(EmissionStore, RefusesForeignAndNewerDatabases) {
  const auto dir = temp_dir("store_refuse");
  const auto exec = [](const fs::path& file, const char* sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  };
  exec(dir / "foreign.sqlite", "CREATE TABLE things(x)");
  EXPECT_THROW(EmissionStore(dir / "foreign.sqlite"), StoreError);
  { EmissionStore created(dir / "newer.sqlite"); }
  exec(dir / "newer.sqlite", "INSERT INTO schema_version VALUES(99, 'later')");
  EXPECT_THROW(EmissionStore(dir / "newer.sqlite"), StoreError);
  EXPECT_THROW(EmissionStore(dir / "missing" / "x.sqlite"), StoreError);
  // Read-only access to an existing database works and refuses a missing one.
  { EmissionStore ok(dir / "ok.sqlite"); }
  EmissionStore reader(dir / "ok.sqlite", {Synchronous::normal, true});
  EXPECT_EQ(reader.schema_version(), EmissionStore::kSchemaVersion);
  EXPECT_THROW(EmissionStore(dir / "absent.sqlite", {Synchronous::normal, true}), StoreError);
  fs::remove_all(dir);
}

TEST(EmissionStore, MigratesAVersionOneDatabaseAndKeepsTheSeries) {
  const auto dir = temp_dir("store_series");
  const auto file = dir / "m.sqlite";
  {
    EmissionStore store(file);
    const auto run = store.begin_run({"m", "fleet.yaml", 60.0});
    store.write(episode_output("ep", EpisodeStatus::running), run);
  }
  // Back to what a version 1 monitor wrote: no series table.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DROP TABLE series; UPDATE schema_version SET version = 1", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_THROW(EmissionStore(file, {Synchronous::normal, true}), StoreError);  // a reader waits
  EmissionStore store(file);
  EXPECT_EQ(store.schema_version(), 2);
  ASSERT_TRUE(store.episode("ep"));  // the version 1 rows are kept

  MonitorSnapshot snap;
  snap.episode_id = "ep";
  snap.tick = 40;
  snap.time_s = 20.0;
  snap.totals = FleetTotals().totals();
  snap.totals[fleet_group()] = {12.0, 0.0, 1.5, 0.0, 3, 2, 7.5};
  snap.totals[class_group(VehicleKind::av)] = {4.0, 0.0, 0.5, 0.0, 1, 0, 6.0};
  const WholeTripTally whole{{VehicleKind::human, {2, 9.0}}};
  SeriesPoint p = series_point(snap, whole, {"ep", 40, 77, 3, 1});
  EXPECT_EQ(p.classes.at("all").whole_trips, 2u);
  EXPECT_DOUBLE_EQ(p.classes.at("human").whole_trip_co2_g, 9.0);
  EXPECT_EQ(p.classes.at("av").whole_trips, 0u);
  EXPECT_EQ(p.commands_missed, 3u);
  // Counts of another episode's clock are not this episode's.
  EXPECT_EQ(series_point(snap, whole, {"other", 40, 77, 3, 1}).commands_missed, 0u);
  store.append(p);
  p.tick = 60;
  p.time_s = 30.0;
  p.classes["all"].co2_g = 20.0;
  store.append(p);
  store.append(p);  // the same tick again replaces it
  const auto series = store.series("ep");
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].tick, 40u);
  EXPECT_DOUBLE_EQ(series[0].classes.at("all").co2_g, 12.0);
  EXPECT_DOUBLE_EQ(series[0].classes.at("av").mean_speed_m_s, 6.0);
  EXPECT_EQ(series[0].classes.at("all").vehicles_finished, 2u);
  EXPECT_EQ(series[0].commands_applied, 77u);
  EXPECT_DOUBLE_EQ(series[1].classes.at("all").co2_g, 20.0);
  EXPECT_EQ(store.series("ep", 40).size(), 1u);
  EXPECT_TRUE(store.series("nothing").empty());
  SeriesPoint orphan = p;
  orphan.episode_id = "no-row";
  EXPECT_THROW(store.append(orphan), StoreError);

  const auto listed = store.episodes(10);
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0].record.episode_id, "ep");
  EXPECT_DOUBLE_EQ(listed[0].co2_g, 77.0);
  EXPECT_FALSE(listed[0].updated_at.empty());
  MonitorOutput trips;
  trips.trips.push_back(sample_trip("ep", "v1"));
  trips.trips.push_back(sample_trip("ep", "v2", true));  // partial: not a whole trip
  store.write(trips, 1);
  const auto tally = store.whole_trips("ep");
  std::uint64_t whole_count = 0;
  for (const auto& [kind, w] : tally) whole_count += w.count;
  EXPECT_EQ(whole_count, 1u);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
TEST(HealthWatch, HeartbeatsMatchesAndPerTickMisses) {
  HealthWatch watch("monitor", {{"simulator", "eco/sim/clock"}, {"policy", "eco/control/command"}});
  const WallTime t0{};
  watch.heard("simulator", 3, t0);
  watch.heard("nobody", 3, t0);
  watch.matched("simulator", 1);
  auto s = watch.services(t0 + milliseconds(1500));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "monitor");
  EXPECT_TRUE(s[0].up);
  EXPECT_TRUE(s[1].up);
  EXPECT_EQ(s[1].samples, 3u);
  ASSERT_TRUE(s[1].last_seen_s);
  EXPECT_DOUBLE_EQ(*s[1].last_seen_s, 1.5);
  EXPECT_FALSE(s[2].up);
  EXPECT_FALSE(s[2].last_seen_s);

  watch.on_clock({"ep", 10, 30, 0, 0});
  watch.on_clock({"ep", 12, 34, 4, 1});  // a clock lost in between: per tick over two
  EXPECT_DOUBLE_EQ(watch.lockstep().missed_per_tick, 2.0);
  EXPECT_DOUBLE_EQ(watch.lockstep().stale_spat_per_tick, 0.5);
  watch.on_clock({"ep", 11, 31, 1, 0});  // older: ignored
  EXPECT_EQ(watch.lockstep().counts.tick, 12u);
  watch.on_clock({"ep2", 0, 0, 0, 0});  // a new episode starts from its own counts
  EXPECT_DOUBLE_EQ(watch.lockstep().missed_per_tick, 0.0);
  EXPECT_EQ(watch.lockstep().counts.episode_id, "ep2");
  watch.on_command("nominal", 3);
  EXPECT_EQ(watch.lockstep().policy, "nominal");
  EXPECT_EQ(watch.lockstep().policy_version, 3u);
}

TEST(LiveBoard, StreamsGetEveryFrameAndASlowOneIsDroppedNotWaitedFor) {
  LiveBoard board(2, 3);
  EXPECT_EQ(board.latest(), nullptr);
  board.publish({});
  auto fast = board.open_stream();
  auto slow = board.open_stream();
  ASSERT_TRUE(fast && slow);
  EXPECT_EQ(board.open_stream(), nullptr);  // max_streams
  // A new stream starts with the latest frame.
  EXPECT_EQ(fast->next(milliseconds(0))->sequence, 1u);
  for (int i = 0; i < 5; ++i) {
    board.publish({});
    EXPECT_EQ(fast->next(milliseconds(0))->sequence, static_cast<std::uint64_t>(i + 2));
  }
  // `slow` never read: once 3 frames queued it was dropped, and publishing never blocked.
  EXPECT_TRUE(slow->dropped());
  EXPECT_EQ(slow->next(milliseconds(0)), nullptr);
  EXPECT_FALSE(fast->dropped());
  EXPECT_EQ(board.streams_dropped(), 1u);
  EXPECT_EQ(board.latest()->sequence, 6u);
  EXPECT_EQ(fast->next(milliseconds(10)), nullptr);  // nothing new: times out
  board.close_stream(slow);
  EXPECT_EQ(board.streams(), 1u);
  EXPECT_NE(board.open_stream(), nullptr);
  board.close();
  EXPECT_TRUE(fast->closed());
  EXPECT_EQ(board.open_stream(), nullptr);
}

// ---------------------------------------------------------------------------------------------
TEST(MonitorConfig, DefaultsRelativePathsAndErrors) {
  const fs::path base = fs::path(ECO_SOURCE_DIR) / "configs/services";
  // The name stands for the file: relative paths (dds.profiles too) are taken from its folder.
  const std::string name = (base / "m.yaml").string();
  const MonitorConfig c = parse_monitor_config("{}", name);
  EXPECT_EQ(c.monitor_id, "emission-monitor");
  EXPECT_EQ(c.window_s, 60.0);
  EXPECT_EQ(c.report_period_s, 1.0);
  EXPECT_EQ(c.silence_timeout_s, 10.0);
  EXPECT_EQ(c.synchronous, Synchronous::normal);
  EXPECT_EQ(c.fleet_config, (base / "../emissions/fleet.yaml").lexically_normal());
  EXPECT_EQ(c.dds.domain, 0);

  // The shipped file parses, with the defaults.
  const MonitorConfig shipped = load_monitor_config(base / "emission_monitor.yaml");
  EXPECT_EQ(shipped.window_s, 60.0);
  EXPECT_TRUE(fs::exists(shipped.fleet_config));
  EXPECT_TRUE(fs::exists(shipped.dds.profiles));

  const auto error_of = [&](const std::string& text) {
    try {
      parse_monitor_config(text, name);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string range = error_of("window_s: 0.5\n");
  EXPECT_NE(range.find("m.yaml:1"), std::string::npos) << range;
  EXPECT_NE(range.find("window_s"), std::string::npos) << range;
  EXPECT_NE(range.find("[1, 86400]"), std::string::npos) << range;
  EXPECT_NE(error_of("windows_s: 60\n").find("unknown key 'windows_s'"), std::string::npos);
  EXPECT_NE(error_of("sqlite_synchronous: off\n").find("normal|full"), std::string::npos);
  EXPECT_NE(error_of("silence_timeout_s: -1\n").find("silence_timeout_s"), std::string::npos);
  EXPECT_NE(error_of("dds: {domain: 300}\n").find("dds.domain"), std::string::npos);
  EXPECT_NE(error_of("monitor_id: ''\n").find("monitor_id"), std::string::npos);

  // The dashboard: off unless asked for; the shipped file turns it on at 127.0.0.1:8787.
  EXPECT_FALSE(c.http.enabled);
  EXPECT_TRUE(shipped.http.enabled);
  EXPECT_EQ(shipped.http.bind, "127.0.0.1");
  EXPECT_EQ(shipped.http.port, 8787);
  EXPECT_TRUE(shipped.http.idm_baseline.empty());
  const MonitorConfig v6 =
      parse_monitor_config("http: {enabled: true, bind: '::1', port: 0}", name);
  EXPECT_EQ(v6.http.bind, "::1");
  EXPECT_EQ(v6.http.port, 0);
  EXPECT_NE(error_of("http: {bind: localhost}\n").find("IPv4 or IPv6 address"), std::string::npos);
  EXPECT_NE(error_of("http: {port: 70000}\n").find("http.port"), std::string::npos);
  EXPECT_NE(error_of("http: {max_streams: 0}\n").find("http.max_streams"), std::string::npos);
  EXPECT_NE(error_of("http: {idm_baseline: no-such.csv}\n").find("does not exist"),
            std::string::npos);
  EXPECT_NE(error_of("http: {prot: 1}\n").find("unknown key 'http.prot'"), std::string::npos);
  const MonitorConfig with_baseline =
      parse_monitor_config("http: {idm_baseline: emission_monitor.yaml}", name);
  EXPECT_EQ(with_baseline.http.idm_baseline, base / "emission_monitor.yaml");
}

TEST(ProfileQos, RaisesMaxSamplesToWhatTheInstancesNeed) {
  eprosima::fastdds::dds::ResourceLimitsQosPolicy l;
  l.max_samples = 200000;
  l.max_instances = 20000;
  l.max_samples_per_instance = 16;
  EXPECT_TRUE(make_allocation_consistent(l));
  EXPECT_EQ(l.max_samples, 320000);
  EXPECT_FALSE(make_allocation_consistent(l));
  l.max_samples = -1;  // unlimited
  EXPECT_FALSE(make_allocation_consistent(l));
}

}  // namespace
}  // namespace eco::fleet_monitor
