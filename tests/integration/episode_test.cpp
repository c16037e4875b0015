// Episodes through real SUMO: the generated signal program as SUMO runs it, and a one-vehicle
// trip whose metrics can be worked out by hand.
#include "sumo/episode.hpp"

#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "common/process.hpp"
#include "emissions/fleet_emissions.hpp"
#include "emissions/model_location.hpp"
#include "scenario/catalog.hpp"
#include "scenario/generator.hpp"
#include "scenario/suite.hpp"
#include "sumo/policy_controller.hpp"
#include "sumo/simulation.hpp"

namespace eco {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = ECO_SOURCE_DIR;

// libsumo holds one simulation per process: every test of this file shares it.
sumo::Simulation& simulation() {
  static sumo::Simulation sim;
  return sim;
}

fs::path temp_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("eco_episode_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SignalProgram, SumoRunsTheStatedGreenYellowAndRed) {
  scenario::SuiteConfig suite = scenario::load_suite(kSource / "configs/scenarios/paper.yaml");
  const auto dir = temp_dir("signals");
  scenario::GenerateOptions options;
  options.out_dir = dir;
  options.limit = 12;  // enough approaches to cover every left-turn treatment
  options.progress = false;
  const auto report = scenario::generate_suite(suite, options);
  std::set<std::string> treatments;
  for (const auto& e : report.scenarios) {
    if (e.penetration != 1.0) continue;
    treatments.insert(std::string(scenario::to_string(e.context.left_turn)));
    simulation().load({"--net-file", e.net_file.string(), "--step-length", "0.5", "--end", "1000",
                       "--no-step-log", "true", "--xml-validation", "never"});
    // The link of the approach's rightmost lane going straight.
    const auto links = libsumo::TrafficLight::getControlledLinks(e.tls_id);
    int index = -1;
    for (std::size_t i = 0; i < links.size(); ++i) {
      for (const auto& l : links[i]) {
        if (l.fromLane == e.approach_edge + "_0" && l.toLane == "E_out_0")
          index = static_cast<int>(i);
      }
    }
    ASSERT_GE(index, 0) << e.scenario_id;
    std::map<char, double> seconds;
    const int cycle_steps = static_cast<int>(e.cycle_s / 0.5);
    for (int k = 0; k < cycle_steps; ++k) libsumo::Simulation::step();  // past the start
    for (int k = 0; k < 2 * cycle_steps; ++k) {
      seconds[static_cast<char>(
          std::tolower(libsumo::TrafficLight::getRedYellowGreenState(e.tls_id)[index]))] += 0.5;
      libsumo::Simulation::step();
    }
    EXPECT_DOUBLE_EQ(seconds['g'], 2 * e.context.green_s) << e.scenario_id;
    EXPECT_DOUBLE_EQ(seconds['y'], 2 * e.yellow_s) << e.scenario_id;
    EXPECT_DOUBLE_EQ(seconds['r'], 2 * e.context.red_s) << e.scenario_id;
  }
  EXPECT_EQ(treatments.size(), 3u);
  fs::remove_all(dir);
}

// A permissive left-turner has no waiting position inside the junction (SUMO's internal
// junction, from which SUMO 1.15 let it start in front of oncoming cars): its one internal lane
// leads to the outgoing lane, so it yields at the stop line.
TEST(Junction, PermissiveLeftTurnersWaitAtTheStopLine) {
  scenario::SuiteConfig suite = scenario::load_suite(kSource / "configs/scenarios/paper.yaml");
  const auto dir = temp_dir("permissive");
  scenario::GenerateOptions options;
  options.out_dir = dir;
  options.limit = 12;
  options.progress = false;
  const auto report = scenario::generate_suite(suite, options);
  int permissive_lefts = 0;
  for (const auto& e : report.scenarios) {
    if (e.penetration != 1.0 || e.context.left_turn != scenario::LeftTurn::unprotected) continue;
    simulation().load({"--net-file", e.net_file.string(), "--end", "1", "--no-step-log", "true",
                       "--xml-validation", "never"});
    const auto links = libsumo::TrafficLight::getControlledLinks(e.tls_id);
    for (const auto& signal : links) {
      for (const auto& l : signal) {
        // Both arterials' lefts (the approach's and the opposing one): yielding 'g' links.
        const bool left = (l.fromLane.starts_with("W_in") && l.toLane.starts_with("N_out")) ||
                          (l.fromLane.starts_with("E_in") && l.toLane.starts_with("S_out"));
        if (!left) continue;
        ++permissive_lefts;
        ASSERT_TRUE(l.viaLane.starts_with(":")) << e.scenario_id;
        // With a waiting position, the link out of the first internal lane passes a second one
        // (SUMO's approachedInternal) behind the internal junction.
        for (const auto& next : libsumo::Lane::getLinks(l.viaLane)) {
          EXPECT_EQ(next.approachedLane, l.toLane) << e.scenario_id;
          EXPECT_EQ(next.approachedInternal, "")
              << e.scenario_id << ": " << l.viaLane << " waits before " << next.approachedInternal;
        }
      }
    }
  }
  EXPECT_GE(permissive_lefts, 2);
  fs::remove_all(dir);
}

TEST(Episode, OneVehicleTripWorkedOutByHand) {
  // A 300 m road at 10 m/s and one human driving at exactly the limit (IDM keeps v = v0): it
  // departs at 30 s with its back on the start, so its front covers 295 m in 29.5 s; never
  // stopping, its CO2 is 29.5 s of NeuralMOVES cruising at 10 m/s.
  const auto dir = temp_dir("by_hand");
  std::ofstream(dir / "road.nod.xml")
      << "<nodes><node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"300\" y=\"0\"/></nodes>\n";
  std::ofstream(dir / "road.edg.xml")
      << "<edges><edge id=\"in\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"10\"/></edges>\n";
  const auto built = run_process({"netconvert", "-n", "road.nod.xml", "-e", "road.edg.xml", "-o",
                                  "road.net.xml", "--xml-validation", "never"},
                                 dir);
  ASSERT_EQ(built.exit_code, 0) << built.output;
  std::ofstream(dir / "road.rou.xml")
      << "<routes><vType id=\"human\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
         "<vehicle id=\"v\" type=\"human\" depart=\"30\" departSpeed=\"10\" departPos=\"base\">"
         "<route edges=\"in\"/></vehicle></routes>\n";

  const auto fleet = emissions::load_fleet_config(kSource / "configs/emissions/fleet.yaml");
  auto model = emissions::NeuralMoves::load(emissions::model_file(fleet.resolved_model_dir()),
                                            fleet.classes());
  const double cruise =
      model.submodel(fleet.class_for("human")).rate_g_per_s(fleet.ambient, 10.0, 0.0, 0.0);
  emissions::FleetEmissions fleet_emissions(fleet, std::move(model));

  sumo::EpisodeSpec spec;
  spec.net_file = dir / "road.net.xml";
  spec.route_file = dir / "road.rou.xml";
  spec.approach_edge = "in";
  spec.timing = {0.5, 25.0, 100.0};
  sumo::EpisodeRunner runner(simulation(), fleet_emissions);
  const auto result = runner.run(spec);
  const auto& m = result.metrics;
  ASSERT_EQ(m.vehicles_counted, 1);
  EXPECT_DOUBLE_EQ(m.travel_time_s, 29.5);
  EXPECT_NEAR(m.mean_speed_m_s, 10.0, 1e-9);
  EXPECT_EQ(m.stops_per_veh, 0.0);
  EXPECT_EQ(m.stopped_time_s, 0.0);
  EXPECT_EQ(m.throughput_veh, 1);
  // Float batch evaluation against the exact double path.
  EXPECT_NEAR(m.co2_g_per_veh, cruise * 29.5, 1e-4 * cruise * 29.5);
  EXPECT_GT(m.sumo_co2_g_per_veh, 0.0);
  EXPECT_EQ(result.steps, 250);
  EXPECT_EQ(result.collisions, 0);
  fs::remove_all(dir);
}

// A 300 m road into a signalised node and 100 m beyond, its light held red; one vehicle of type
// `type` departing at 30 s at 10 m/s. The safety counters must see exactly what is forced here.
struct RedLightRoad {
  fs::path dir;
  sumo::EpisodeSpec spec;
};

RedLightRoad red_light_road(const std::string& name, const std::string& type_attributes) {
  RedLightRoad road{temp_dir(name), {}};
  const auto& dir = road.dir;
  std::ofstream(dir / "road.nod.xml")
      << "<nodes><node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"300\" y=\"0\" "
         "type=\"traffic_light\"/><node id=\"c\" x=\"400\" y=\"0\"/></nodes>\n";
  std::ofstream(dir / "road.edg.xml")
      << "<edges><edge id=\"in\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"10\"/>"
         "<edge id=\"out\" from=\"b\" to=\"c\" numLanes=\"1\" speed=\"10\"/></edges>\n";
  const auto built = run_process({"netconvert", "-n", "road.nod.xml", "-e", "road.edg.xml", "-o",
                                  "road.net.xml", "--xml-validation", "never"},
                                 dir);
  EXPECT_EQ(built.exit_code, 0) << built.output;
  std::ofstream(dir / "road.rou.xml")
      << "<routes><vType id=\"t\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\" "
      << type_attributes
      << "/><vehicle id=\"v\" type=\"t\" depart=\"30\" departSpeed=\"10\" departPos=\"base\">"
         "<route edges=\"in out\"/></vehicle></routes>\n";
  road.spec.net_file = dir / "road.net.xml";
  road.spec.route_file = dir / "road.rou.xml";
  road.spec.approach_edge = "in";
  road.spec.timing = {0.5, 25.0, 100.0};
  return road;
}

// Acts on vehicle v through libsumo directly, as a misbehaving controller could.
class ForcedDriving final : public sumo::AvController {
 public:
  explicit ForcedDriving(std::function<void(double)> act) : act_(std::move(act)) {}
  void before_step(double time_s) override {
    for (const auto& tls : libsumo::TrafficLight::getIDList()) {
      libsumo::TrafficLight::setRedYellowGreenState(tls, "r");
    }
    if (libsumo::Vehicle::getIDCount() > 0) act_(time_s);
  }

 private:
  std::function<void(double)> act_;
};

emissions::FleetEmissions fleet_emissions() {
  const auto fleet = emissions::load_fleet_config(kSource / "configs/emissions/fleet.yaml");
  auto model = emissions::NeuralMoves::load(emissions::model_file(fleet.resolved_model_dir()),
                                            fleet.classes());
  return emissions::FleetEmissions(fleet, std::move(model));
}

TEST(Safety, ADriverThatStopsAtTheRedLightViolatesNothing) {
  auto road = red_light_road("safe", "");
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  ForcedDriving nothing([](double) {});
  const auto result = runner.run(road.spec, &nothing);
  EXPECT_EQ(result.red_light_violations, 0);
  EXPECT_EQ(result.emergency_brakes, 0);
  EXPECT_EQ(result.collisions, 0);
  fs::remove_all(road.dir);
}

TEST(Safety, RunningTheRedLightAndSlammingTheBrakesAreCounted) {
  auto road = red_light_road("unsafe", "");
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  // Every check off: v keeps 10 m/s through the red light, then stops dead from 10 m/s in one
  // step (20 m/s²) on the far side; once stopped it stays, so one braking manoeuvre.
  ForcedDriving reckless([](double) {
    if (libsumo::Vehicle::getIDList().empty()) return;
    libsumo::Vehicle::setSpeedMode("v", 0);
    const bool past = libsumo::Vehicle::getRoadID("v") == "out";
    libsumo::Vehicle::setSpeed("v", past && libsumo::Vehicle::getLanePosition("v") > 20 ? 0 : 10);
  });
  // Counted apart for the AVs when v is of their type, and only then.
  road.spec.av_type = "t";
  const auto as_av = runner.run(road.spec, &reckless);
  EXPECT_EQ(as_av.red_light_violations, 1);
  EXPECT_EQ(as_av.emergency_brakes, 1);
  EXPECT_EQ(as_av.av_emergency_brakes, 1);
  road.spec.av_type = "av";
  const auto as_human = runner.run(road.spec, &reckless);
  EXPECT_EQ(as_human.emergency_brakes, 1);
  EXPECT_EQ(as_human.av_emergency_brakes, 0);
  fs::remove_all(road.dir);
}

// Always asks for 2.6 m/s², which the AV type (accel 1) cannot deliver: SUMO's checks hold every
// such command back, and each is counted as limited.
class FlatOut final : public control::Policy {
 public:
  std::string name() const override { return "flat-out"; }
  std::optional<control::Decision> decide(const control::Perception&) override {
    return control::Decision{2.6, 2.6, 0.0};
  }
};

struct FlatOutRun {
  sumo::EpisodeResult result;
  long commands = 0;
};

// Runs the road's episode with every AV of type "av" commanded flat out through the safety layer.
FlatOutRun run_flat_out(sumo::EpisodeSpec spec) {
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  FlatOut policy;
  sumo::PolicyController controller(policy, "av", 0.5, control::SafeFollowing{});
  FlatOutRun run{runner.run(spec, &controller), 0};
  run.commands = controller.commands();
  return run;
}

TEST(Safety, CommandsSumoHoldsBackAreCountedAsLimited) {
  auto road = red_light_road("limited", "accel=\"1\" maxSpeed=\"30\"");
  std::ofstream(road.dir / "road.rou.xml")
      << "<routes><vType id=\"av\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\" accel=\"1\"/>"
         "<vehicle id=\"v\" type=\"av\" depart=\"30\" departSpeed=\"0\" departPos=\"base\">"
         "<route edges=\"in out\"/></vehicle></routes>\n";
  const auto run = run_flat_out(road.spec);
  EXPECT_GT(run.commands, 10);
  EXPECT_GT(run.result.limited_commands, 10);
  EXPECT_LE(run.result.limited_commands, run.commands);
  fs::remove_all(road.dir);
}

// The AVs' safety layer, not SUMO's IDM, keeps a commanded AV off its leader: flat out towards a
// car stopped 150 m ahead, the AV is commanded every step (SUMO's own safe speed is off for it),
// and stops right behind the car without touching it.
TEST(Safety, TheSafetyLayerStopsAFlatOutAvBehindAStoppedCar) {
  auto road = red_light_road("behind", "");
  std::ofstream(road.dir / "road.rou.xml")
      << "<routes><vType id=\"human\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
         "<vType id=\"av\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
         "<vehicle id=\"parked\" type=\"human\" depart=\"0\" departPos=\"150\">"
         "<route edges=\"in out\"/><stop lane=\"in_0\" endPos=\"150\" duration=\"1000\"/>"
         "</vehicle>"
         "<vehicle id=\"v\" type=\"av\" depart=\"26\" departSpeed=\"10\" departPos=\"base\">"
         "<route edges=\"in out\"/></vehicle></routes>\n";
  double gap_at_end = -1.0;
  road.spec.on_step = [&] {
    const auto leader = libsumo::Vehicle::getLeader("v", 250.0);
    if (!leader.first.empty()) gap_at_end = leader.second + libsumo::Vehicle::getMinGap("v");
    return true;
  };
  const auto run = run_flat_out(road.spec);
  EXPECT_GT(run.commands, 100);
  EXPECT_EQ(run.result.collisions, 0);
  EXPECT_GE(gap_at_end, control::SafeFollowing{}.min_gap_m - 0.01);
  EXPECT_LE(gap_at_end, 10.0);  // it did close in: stopped right behind, not far back
  fs::remove_all(road.dir);
}

// Leaves every AV to SUMO's driver model, as the nominal controller does in its IDM mode.
class DriverModel final : public control::Policy {
 public:
  std::string name() const override { return "driver-model"; }
  std::optional<control::Decision> decide(const control::Perception&) override {
    return std::nullopt;
  }
};

// The light turns yellow, then red, as v (10 m/s) comes within 15 m of the stop line: still room
// to stop braking at 4.5 m/s² (11 m), so SUMO's drivers stop; its IDM does so at up to its
// emergency deceleration (9 m/s²). An AV left to that IDM brakes no harder than the AVs plan to.
TEST(Safety, AnAvLeftToTheDriverModelStopsForAYellowWithinTheComfortLimit) {
  auto road = red_light_road("yellow", "");
  bool switched = false;
  double switched_at = 0.0;
  road.spec.on_step = [&] {
    const double now = libsumo::Simulation::getTime();
    if (!switched && libsumo::Vehicle::getIDCount() > 0 &&
        libsumo::Vehicle::getRoadID("v") == "in" &&
        libsumo::Vehicle::getLanePosition("v") >= libsumo::Lane::getLength("in_0") - 15.0) {
      switched = true;
      switched_at = now;
    }
    const char* state = !switched ? "G" : now < switched_at + 3.0 ? "y" : "r";
    for (const auto& tls : libsumo::TrafficLight::getIDList()) {
      libsumo::TrafficLight::setRedYellowGreenState(tls, state);
    }
    return true;
  };
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  const auto human = runner.run(road.spec, nullptr);
  ASSERT_TRUE(switched);
  EXPECT_EQ(human.emergency_brakes, 1);  // the IDM's own hard stop: the test's premise
  EXPECT_EQ(human.red_light_violations, 0);

  switched = false;
  DriverModel model;
  sumo::PolicyController controller(model, "t", 0.5, control::SafeFollowing{});
  road.spec.av_type = "t";
  const auto av = runner.run(road.spec, &controller);
  ASSERT_TRUE(switched);
  EXPECT_EQ(av.emergency_brakes, 0);
  EXPECT_EQ(av.red_light_violations, 0);
  EXPECT_EQ(av.collisions, 0);
  fs::remove_all(road.dir);
}

}  // namespace
}  // namespace eco
