// Episodes through real SUMO: the generated signal program as SUMO runs it, and a one-vehicle
// trip whose metrics can be worked out by hand.
#include "sumo/episode.hpp"

#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>

#include "common/process.hpp"
#include "emissions/fleet_emissions.hpp"
#include "emissions/model_location.hpp"
#include "learn/ppo_trainer.hpp"
#include "rl/observation.hpp"
#include "rl/rollout.hpp"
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

// The first `approaches` approaches of the paper suite, generated into `dir`.
scenario::GenerateReport paper_suite_prefix(const fs::path& dir, int approaches) {
  scenario::GenerateOptions options;
  options.out_dir = dir;
  options.limit = approaches;
  options.progress = false;
  return scenario::generate_suite(scenario::load_suite(kSource / "configs/scenarios/paper.yaml"),
                                  options);
}

// Builds `name`.net.xml in `dir` with netconvert from plain node and edge XML.
void build_network(const fs::path& dir, const std::string& name, const std::string& nodes,
                   const std::string& edges) {
  std::ofstream(dir / (name + ".nod.xml")) << "<nodes>" << nodes << "</nodes>\n";
  std::ofstream(dir / (name + ".edg.xml")) << "<edges>" << edges << "</edges>\n";
  const auto built = run_process({"netconvert", "-n", name + ".nod.xml", "-e", name + ".edg.xml",
                                  "-o", name + ".net.xml", "--xml-validation", "never"},
                                 dir);
  EXPECT_EQ(built.exit_code, 0) << built.output;
}

TEST(SignalProgram, SumoRunsTheStatedGreenYellowAndRed) {
  const auto dir = temp_dir("signals");
  // Enough approaches to cover every left-turn treatment.
  const auto report = paper_suite_prefix(dir, 12);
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
  const auto dir = temp_dir("permissive");
  const auto report = paper_suite_prefix(dir, 12);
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

// An episode on `dir`/road.net.xml with road.rou.xml, approach `in`: 25 s of warm-up, 100 s
// measured, 0.5 s steps.
sumo::EpisodeSpec road_spec(const fs::path& dir) {
  sumo::EpisodeSpec spec;
  spec.net_file = dir / "road.net.xml";
  spec.route_file = dir / "road.rou.xml";
  spec.approach_edge = "in";
  spec.timing = {0.5, 25.0, 100.0};
  return spec;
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

  const sumo::EpisodeSpec spec = road_spec(dir);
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
  EXPECT_DOUBLE_EQ(m.approach_co2_g_per_veh, m.co2_g_per_veh);  // the road ends on the approach
  EXPECT_EQ(result.steps, 250);
  EXPECT_EQ(result.collisions, 0);
  fs::remove_all(dir);
}

// A 300 m road from a into signalised node b, and on 100 m to c.
constexpr const char* kRoadNodes =
    "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"300\" y=\"0\" type=\"traffic_light\"/>"
    "<node id=\"c\" x=\"400\" y=\"0\"/>";
constexpr const char* kRoadEdges =
    "<edge id=\"in\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"10\"/>"
    "<edge id=\"out\" from=\"b\" to=\"c\" numLanes=\"1\" speed=\"10\"/>";

// A 300 m road into a signalised node and 100 m beyond, its light held red; one vehicle of type
// `type` departing at 30 s at 10 m/s. The safety counters must see exactly what is forced here.
struct RedLightRoad {
  fs::path dir;
  sumo::EpisodeSpec spec;
};

RedLightRoad red_light_road(const std::string& name, const std::string& type_attributes) {
  RedLightRoad road{temp_dir(name), {}};
  const auto& dir = road.dir;
  build_network(dir, "road", kRoadNodes, kRoadEdges);
  std::ofstream(dir / "road.rou.xml")
      << "<routes><vType id=\"t\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\" "
      << type_attributes
      << "/><vehicle id=\"v\" type=\"t\" depart=\"30\" departSpeed=\"10\" departPos=\"base\">"
         "<route edges=\"in out\"/></vehicle></routes>\n";
  road.spec = road_spec(dir);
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

TEST(Episode, AVehicleInsertedUpstreamOfTheApproachIsMeasuredOverItsWholeTrip) {
  // A network not made by the suite generator may insert the approach's traffic upstream of it
  // (IntersectionZoo feeds its approaches through a signalised merge): a 200 m feeder into the
  // 300 m approach `in`, then 100 m out. One vehicle drives all three at the 10 m/s limit; one
  // drives only `out`, never on the approach, and is not measured.
  const auto dir = temp_dir("upstream");
  build_network(dir, "road",
                "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"200\" y=\"0\"/>"
                "<node id=\"c\" x=\"500\" y=\"0\"/><node id=\"d\" x=\"600\" y=\"0\"/>",
                "<edge id=\"feeder\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"10\"/>"
                "<edge id=\"in\" from=\"b\" to=\"c\" numLanes=\"1\" speed=\"10\"/>"
                "<edge id=\"out\" from=\"c\" to=\"d\" numLanes=\"1\" speed=\"10\"/>");
  std::ofstream(dir / "road.rou.xml")
      << "<routes><vType id=\"human\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
         "<vehicle id=\"through\" type=\"human\" depart=\"30\" departSpeed=\"10\" "
         "departPos=\"base\"><route edges=\"feeder in out\"/></vehicle>"
         "<vehicle id=\"elsewhere\" type=\"human\" depart=\"30\" departSpeed=\"10\" "
         "departPos=\"base\"><route edges=\"out\"/></vehicle></routes>\n";
  auto emissions = fleet_emissions();
  const sumo::EpisodeSpec spec = road_spec(dir);
  sumo::EpisodeRunner runner(simulation(), emissions);
  const auto m = runner.run(spec).metrics;
  ASSERT_EQ(m.vehicles_counted, 1);
  EXPECT_EQ(m.throughput_veh, 1);
  // From insertion on the feeder: its front covers 595 m (and the junctions' few metres) at
  // 10 m/s; timed from the approach edge on it would be about 40 s.
  EXPECT_NEAR(m.travel_time_s, 59.5, 1.0);
  // At constant speed the approach's share of the CO2 is its share of the time: 30 s of it.
  EXPECT_NEAR(m.approach_co2_g_per_veh / m.co2_g_per_veh, 30.0 / m.travel_time_s, 0.02);
  EXPECT_EQ(m.stopped_time_s, 0.0);
  fs::remove_all(dir);
}

// The signal-free reference: on generated approaches of every left-turn treatment, the links from
// the approach are green and every other link red at every step, so next to nobody on the
// approach stops, while under the planned signals most of its vehicles stop at the red.
TEST(Episode, TheSignalFreeReferenceHoldsTheApproachGreenAndEveryOtherLinkRed) {
  const auto dir = temp_dir("approach_green");
  const auto report = paper_suite_prefix(dir, 12);
  auto emissions = fleet_emissions();
  std::set<std::string> treatments;
  for (const auto& e : report.scenarios) {
    if (e.penetration != 1.0 ||
        !treatments.insert(std::string(scenario::to_string(e.context.left_turn))).second) {
      continue;
    }
    sumo::EpisodeSpec spec;
    spec.net_file = e.net_file;
    spec.route_file = e.route_file;
    spec.approach_edge = e.approach_edge;
    spec.timing = {0.5, 25.0, 300.0};
    long steps_checked = 0;
    spec.on_step = [&] {
      const auto state = libsumo::TrafficLight::getRedYellowGreenState(e.tls_id);
      const auto links = libsumo::TrafficLight::getControlledLinks(e.tls_id);
      EXPECT_EQ(state.size(), links.size()) << e.scenario_id;
      for (std::size_t i = 0; i < links.size() && i < state.size(); ++i) {
        const bool from_approach = links[i].front().fromLane.starts_with(e.approach_edge + "_");
        EXPECT_EQ(state[i], from_approach ? 'G' : 'r') << e.scenario_id << " link " << i;
      }
      ++steps_checked;
      return true;
    };
    sumo::EpisodeRunner runner(simulation(), emissions);
    spec.approach_green = true;
    const auto free = runner.run(spec).metrics;
    EXPECT_EQ(steps_checked, 650) << e.scenario_id;
    spec.on_step = {};
    spec.approach_green = false;
    const auto planned = runner.run(spec).metrics;
    ASSERT_GT(free.vehicles_counted, 0) << e.scenario_id;
    // A vehicle waiting for a gap to change lanes can still stop, now and then.
    EXPECT_LT(free.stops_per_veh, 0.1) << e.scenario_id;
    EXPECT_GT(planned.stops_per_veh, 0.5) << e.scenario_id;
    EXPECT_LT(free.co2_g_per_veh, planned.co2_g_per_veh) << e.scenario_id;
  }
  EXPECT_EQ(treatments.size(), 3u);
  fs::remove_all(dir);
}

TEST(Episode, TheSignalFreeReferenceNeedsTheApproach) {
  auto road = red_light_road("approach_green_no_edge", "");
  road.spec.approach_green = true;
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  road.spec.approach_edge = "";
  EXPECT_THROW(runner.run(road.spec), std::invalid_argument);
  road.spec.approach_edge = "out";  // no signal controls a link from it
  EXPECT_THROW(runner.run(road.spec), std::runtime_error);
  fs::remove_all(road.dir);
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

// Always asks for the same acceleration: flat out, 2.6 m/s², is more than an AV type with accel 1
// can deliver, so SUMO's checks hold every such command back and each is counted as limited.
class Constant final : public control::Policy {
 public:
  explicit Constant(double accel_m_s2) : accel_(accel_m_s2) {}
  std::string name() const override { return "constant"; }
  std::optional<control::Decision> decide(const control::Perception&) override {
    return control::Decision{accel_, accel_, 0.0};
  }

 private:
  double accel_;
};

struct CommandedRun {
  sumo::EpisodeResult result;
  long commands = 0;
};

// Runs the episode with every AV of type "av" commanded `accel_m_s2` through the safety layer.
CommandedRun run_commanded(sumo::EpisodeSpec spec, double accel_m_s2) {
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  Constant policy(accel_m_s2);
  sumo::PolicyController controller(policy, "av", 0.5, control::SafeFollowing{});
  CommandedRun run{runner.run(spec, &controller), 0};
  run.commands = controller.commands();
  return run;
}

constexpr double kFlatOut_m_s2 = 2.6;

TEST(Safety, CommandsSumoHoldsBackAreCountedAsLimited) {
  auto road = red_light_road("limited", "accel=\"1\" maxSpeed=\"30\"");
  std::ofstream(road.dir / "road.rou.xml")
      << "<routes><vType id=\"av\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\" accel=\"1\"/>"
         "<vehicle id=\"v\" type=\"av\" depart=\"30\" departSpeed=\"0\" departPos=\"base\">"
         "<route edges=\"in out\"/></vehicle></routes>\n";
  const auto run = run_commanded(road.spec, kFlatOut_m_s2);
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
  const auto run = run_commanded(road.spec, kFlatOut_m_s2);
  EXPECT_GT(run.commands, 100);
  EXPECT_EQ(run.result.collisions, 0);
  EXPECT_GE(gap_at_end, control::SafeFollowing{}.min_gap_m - 0.01);
  EXPECT_LE(gap_at_end, 10.0);  // it did close in: stopped right behind, not far back
  fs::remove_all(road.dir);
}

// A crossroads: the road of red_light_road, `road_lanes` lanes wide (with more than one, as many
// lanes back the other way, for a wide junction), crossed at its light by a one-lane road from
// the north (edge "north") to the south. Human f comes from the north, departing at 26 s at
// 10 m/s; AV v from the west, on the rightmost lane, departing at `v_depart_s` and
// `v_depart_pos_m` at 10 m/s. SUMO signal states, set every step: `v_state` for the links from
// v's road, `f_state` for the others.
struct Crossroads {
  fs::path dir;
  sumo::EpisodeSpec spec;
};

// The crossroads' signals: `v_state` for the links from the approach `in`, `f_state` for the rest.
void set_crossroads_signals(char v_state, char f_state) {
  for (const auto& tls : libsumo::TrafficLight::getIDList()) {
    std::string state;
    for (const auto& links : libsumo::TrafficLight::getControlledLinks(tls)) {
      state += !links.empty() && links.front().fromLane.starts_with("in_") ? v_state : f_state;
    }
    libsumo::TrafficLight::setRedYellowGreenState(tls, state);
  }
}

Crossroads crossroads(const std::string& name, double v_depart_s, double v_depart_pos_m,
                      char v_state, char f_state, int road_lanes = 1) {
  Crossroads cross{temp_dir(name), {}};
  const auto& dir = cross.dir;
  const std::string lanes = std::to_string(road_lanes);
  build_network(
      dir, "cross",
      std::string(kRoadNodes) +
          "<node id=\"n\" x=\"300\" y=\"100\"/><node id=\"s\" x=\"300\" y=\"-100\"/>",
      "<edge id=\"in\" from=\"a\" to=\"b\" numLanes=\"" + lanes +
          "\" speed=\"10\"/><edge id=\"out\" from=\"b\" to=\"c\" numLanes=\"" + lanes +
          "\" speed=\"10\"/><edge id=\"back_in\" from=\"c\" to=\"b\" numLanes=\"" + lanes +
          "\" speed=\"10\"/><edge id=\"back_out\" from=\"b\" to=\"a\" numLanes=\"" + lanes +
          "\" speed=\"10\"/>"
          "<edge id=\"north\" from=\"n\" to=\"b\" numLanes=\"1\" speed=\"10\"/>"
          "<edge id=\"south\" from=\"b\" to=\"s\" numLanes=\"1\" speed=\"10\"/>");
  std::ofstream(dir / "cross.rou.xml")
      << "<routes><vType id=\"human\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
         "<vType id=\"av\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
         "<vehicle id=\"f\" type=\"human\" depart=\"26\" departSpeed=\"10\" departPos=\"base\">"
         "<route edges=\"north south\"/></vehicle>"
         "<vehicle id=\"v\" type=\"av\" depart=\""
      << v_depart_s << "\" departSpeed=\"10\" departLane=\"0\" departPos=\"" << v_depart_pos_m
      << "\"><route edges=\"in out\"/></vehicle></routes>\n";
  cross.spec.net_file = dir / "cross.net.xml";
  cross.spec.route_file = dir / "cross.rou.xml";
  cross.spec.approach_edge = "in";
  cross.spec.av_type = "av";
  cross.spec.timing = {0.5, 25.0, 100.0};
  cross.spec.on_step = [v_state, f_state] {
    set_crossroads_signals(v_state, f_state);
    return true;
  };
  return cross;
}

bool in_network(const std::string& vehicle) {
  const auto ids = libsumo::Vehicle::getIDList();
  return std::find(ids.begin(), ids.end(), vehicle) != ids.end();
}

// A crossroads, its light held green for everyone: AV v cruises in from the west with priority
// while a car from the north, which should have yielded, stands in the middle of the junction
// across v's path. Near a junction with a foe inside, the fleet gives the AV all of SUMO's checks
// back (speed mode 31), whose safe speed takes the car for a leader at the conflict point: v
// waits, and nobody collides. (Here SUMO also reports the car as v's leader, so the AV's own layer
// would stop it too; the rule is for the foes it does not report, as a left-turner in a0179-p100
// of the paper suite was.)
TEST(Safety, AnAvNearAJunctionAFoeIsCrossingWaitsForIt) {
  // Priority for v's approach, a permissive green (yield) for the foe's.
  auto cross = crossroads("foe", 33, 160, 'G', 'g');
  ASSERT_FALSE(::testing::Test::HasFailure());
  auto& spec = cross.spec;
  double slowest_before_junction = 1e9;
  bool commanded = false, all_checks_near_foe = false;
  spec.on_step = [&, signals = spec.on_step] {
    signals();
    if (in_network("f")) {
      const std::string lane = libsumo::Vehicle::getLaneID("f");
      if (lane.starts_with(":") &&
          libsumo::Vehicle::getLanePosition("f") >= libsumo::Lane::getLength(lane) / 2) {
        libsumo::Vehicle::setSpeedMode("f", 0);
        libsumo::Vehicle::setSpeed("f", 0);  // stands across the junction from here on
      }
    }
    if (in_network("v") && libsumo::Vehicle::getRoadID("v") == "in") {
      slowest_before_junction = std::min(slowest_before_junction, libsumo::Vehicle::getSpeed("v"));
      // The speed mode the fleet set for the coming step: commanded (26), then all of SUMO's
      // checks (31) near the junction.
      const int mode = libsumo::Vehicle::getSpeedMode("v");
      commanded = commanded || mode == 26;
      all_checks_near_foe = all_checks_near_foe || (commanded && mode == 31);
    }
    return true;
  };
  const auto run = run_commanded(spec, 0.0);  // cruising at 10 m/s
  EXPECT_GT(run.commands, 10);
  EXPECT_EQ(run.result.collisions, 0);
  EXPECT_LT(slowest_before_junction, 0.1);  // it waited before the junction
  EXPECT_TRUE(all_checks_near_foe);
  fs::remove_all(cross.dir);
}

// The other way round, as at a side road's green in the paper suite: f waits near its line until
// 40 s, then starts across the wide junction on its green while v cruises toward its red. As f
// enters the junction, SUMO reports it as v's leader 0 m ahead (a gap that stands for the time f
// needs to clear v's path) while v is still 30 m before its line; the AV's layer braked v at
// 9 m/s² for it. v stops on its line, braking no harder than comfortable, and runs no red.
TEST(Safety, AnAvBeforeItsRedLineIsNotBrakedHardByAFoeCrossingOnItsGreen) {
  auto cross = crossroads("crossing", 40, 233, 'r', 'G', 4);
  ASSERT_FALSE(::testing::Test::HasFailure());
  auto& spec = cross.spec;
  bool foe_ahead_far_from_line = false;
  double v_stopped_at = -1.0;
  spec.on_step = [&, signals = spec.on_step] {
    signals();
    if (in_network("f")) {
      const bool held =
          libsumo::Simulation::getTime() < 40.0 && libsumo::Vehicle::getRoadID("f") == "north" &&
          libsumo::Lane::getLength("north_0") - libsumo::Vehicle::getLanePosition("f") < 25.0;
      libsumo::Vehicle::setSpeed("f", held ? 0.0 : -1.0);
    }
    if (in_network("v") && libsumo::Vehicle::getRoadID("v") == "in") {
      const double to_line =
          libsumo::Lane::getLength("in_0") - libsumo::Vehicle::getLanePosition("v");
      const auto leader = libsumo::Vehicle::getLeader("v", 250.0);
      foe_ahead_far_from_line =
          foe_ahead_far_from_line || (leader.first == "f" && leader.second < 5.0 && to_line > 20.0);
      if (libsumo::Vehicle::getSpeed("v") < 0.01) v_stopped_at = to_line;
    }
    return true;
  };
  const auto run = run_commanded(spec, 0.0);  // cruising at 10 m/s
  EXPECT_TRUE(foe_ahead_far_from_line);       // the test's premise
  EXPECT_EQ(run.result.av_emergency_brakes, 0);
  EXPECT_EQ(run.result.red_light_violations, 0);
  EXPECT_EQ(run.result.collisions, 0);
  EXPECT_GE(v_stopped_at, 0.0);
  EXPECT_LT(v_stopped_at, 1.0);  // on its line
  fs::remove_all(cross.dir);
}

// Leaves every AV to SUMO's driver model, as the nominal controller does in its IDM mode.
class DriverModel final : public control::Policy {
 public:
  std::string name() const override { return "driver-model"; }
  std::optional<control::Decision> decide(const control::Perception&) override {
    return std::nullopt;
  }
};

// Commands every controllable AV flat out through an AvFleet of its own, whatever the fleet
// says of it: the fleet's guarantee, beneath any controller that would not ask.
class FlatOutThroughTheFleet final : public sumo::AvController {
 public:
  void before_step(double /*time_s*/) override {
    for (const auto& id : fleet_.controllable()) {
      fleet_.apply(id, sumo::perceive(id).perception, kFlatOut_m_s2);
      ++commands;
    }
  }
  void after_step() override { fleet_.settle(); }
  long commands = 0;

 private:
  sumo::AvFleet fleet_{"av", 0.5, control::SafeFollowing{}};
};

// A permissive green for v ('g': yield), the crossing road's green for f, whose path v's crosses:
// whether f leaves a gap wide enough is SUMO's gap acceptance to judge. The fleet leaves an AV
// there to SUMO's driver model whatever it is commanded, so the policy is not even asked: an AV
// commanded flat out drives exactly the trajectory of one left to the driver model, and nobody
// collides.
TEST(Safety, AnAvAtAPermissiveGreenIsLeftToTheDriverModel) {
  auto cross = crossroads("permissive", 28, 200, 'g', 'G');
  ASSERT_FALSE(::testing::Test::HasFailure());
  auto& spec = cross.spec;
  std::vector<std::pair<std::string, double>> trajectory;  // v's lane and position per step
  spec.on_step = [&, signals = spec.on_step] {
    signals();
    if (in_network("v")) {
      trajectory.emplace_back(libsumo::Vehicle::getLaneID("v"),
                              libsumo::Vehicle::getLanePosition("v"));
    }
    return true;
  };
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  DriverModel model;
  sumo::PolicyController left_alone(model, "av", 0.5, control::SafeFollowing{});
  const auto uncommanded = runner.run(spec, &left_alone);
  const auto driven = trajectory;
  trajectory.clear();
  const auto flat_out = run_commanded(spec, kFlatOut_m_s2);
  EXPECT_EQ(flat_out.commands, 0);  // the policy was not asked
  EXPECT_EQ(uncommanded.collisions, 0);
  EXPECT_EQ(flat_out.result.collisions, 0);
  ASSERT_FALSE(driven.empty());
  EXPECT_EQ(trajectory, driven);
  trajectory.clear();
  FlatOutThroughTheFleet through_the_fleet;
  const auto forced = runner.run(spec, &through_the_fleet);
  EXPECT_GT(through_the_fleet.commands, 10);
  EXPECT_EQ(forced.collisions, 0);
  EXPECT_EQ(trajectory, driven);
  fs::remove_all(cross.dir);
}

// The drivers first before a permissive line whose link is closed (SUMO's own answer for a car
// arriving now) and whose IDM stop speed would carry them past their stopping point in one step.
std::vector<std::string> at_risk_before_closed_permissive_line() {
  std::vector<std::string> out;
  for (const auto& tls : libsumo::TrafficLight::getIDList()) {
    const auto links = libsumo::TrafficLight::getControlledLinks(tls);
    const auto state = libsumo::TrafficLight::getRedYellowGreenState(tls);
    std::set<std::string> lanes;
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (state[i] == 'g') {
        for (const auto& l : links[i]) lanes.insert(l.fromLane);
      }
    }
    for (const auto& lane : lanes) {
      const auto ids = libsumo::Lane::getLastStepVehicleIDs(lane);
      if (ids.empty()) continue;
      const auto& first = ids.back();
      const auto next = libsumo::Vehicle::getNextTLS(first);
      if (next.empty() || next.front().state != 'g') continue;
      const auto& via = links[static_cast<std::size_t>(next.front().tlIndex)].front().viaLane;
      bool closed = false;
      for (const auto& c : libsumo::Lane::getLinks(lane)) {
        if (c.approachedInternal == via) closed = !c.isOpen;
      }
      const double gap = std::max(0.0, next.front().dist - 0.1);
      const double wait =
          libsumo::Vehicle::getStopSpeed(first, libsumo::Vehicle::getSpeed(first), gap);
      if (closed && wait * 0.5 > gap) out.push_back(first);
    }
  }
  return out;
}

// SUMO 1.15's IDM, waiting at a permissive line, can end a step past it
// (sumo/permissive_stop_bound.hpp). Over the unprotected-left approaches among the paper suite's
// first ones, under IDM: a driver first at a permissive line whose link is closed (a foe
// approaching) and whose stop speed would carry it past the line in the step. SUMO's IDM alone
// drives some of them onto the junction; with the bound none leaves its lane in that step.
TEST(Safety, ADriverWaitingAtAPermissiveLineStaysBehindIt) {
  const auto dir = temp_dir("creep");
  // 5 such moments under SUMO's IDM alone, 4 of them onto the junction.
  const auto report = paper_suite_prefix(dir, 12);
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  std::map<bool, int> crept;  // bound on or off → drivers onto the junction past a closed line
  for (const bool bound : {false, true}) {
    for (const auto& e : report.scenarios) {
      if (e.context.left_turn != scenario::LeftTurn::unprotected) continue;
      sumo::EpisodeSpec spec;
      spec.net_file = e.net_file;
      spec.route_file = e.route_file;
      spec.approach_edge = e.approach_edge;
      spec.timing = {0.5, 25.0, 600.0};
      spec.permissive_stop_bound = bound;
      std::vector<std::string> watched;  // at risk in the coming step
      spec.on_step = [&] {
        for (const auto& id : watched) {
          if (in_network(id) && libsumo::Vehicle::getLaneID(id).starts_with(":")) ++crept[bound];
        }
        watched = at_risk_before_closed_permissive_line();
        return true;
      };
      runner.run(spec, nullptr);
    }
  }
  EXPECT_GT(crept[false], 0);  // the premise: SUMO 1.15's IDM on its own
  EXPECT_EQ(crept[true], 0);
  fs::remove_all(dir);
}

// An actor of a small untrained network: the mean of its residual (MRTL) or action (MTL) is 0.
rl::Actor untrained_actor(rl::PolicyKind kind) {
  learn::PpoConfig ppo;
  ppo.actor_hidden = {8};
  return rl::Actor(kind, learn::make_actor(ppo, rl::kObservationSize, 1),
                   learn::ObservationNormalizer(rl::kObservationSize), control::NominalParams{});
}

// In training, too: an MTL actor's AV approaching a permissive green all the way to the junction
// takes no decision there (its action would have no consequence), and one approaching a
// protected green decides every step.
TEST(Safety, ARolloutRecordsNoActionAtAPermissiveGreen) {
  const rl::Actor actor = untrained_actor(rl::PolicyKind::mtl);
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  std::map<char, long> decisions;
  for (const char state : {'g', 'G'}) {
    auto cross = crossroads(std::string("rollout_") + state, 28, 200, state, 'r');
    ASSERT_FALSE(::testing::Test::HasFailure());
    rl::RolloutCollector collector(actor, rl::RewardWeights{}, 0.99, "av", 0.5, emissions, 1);
    runner.run(cross.spec, &collector);
    decisions[state] = collector.decisions();
    fs::remove_all(cross.dir);
  }
  EXPECT_EQ(decisions['g'], 0);
  EXPECT_GT(decisions['G'], 10);
}

// An MRTL AV decides on its protected green; once the green turns permissive the driver model
// drives it to the junction. Those steps lengthen its last decision's span, their rewards
// discounted by gamma within it: the same episode (the same sampled actions) booked with
// gamma 0 and 1 has the same steps and durations, and differs only in the rewards of the
// decisions that span more than one environment step.
TEST(Rollout, BooksTheDriverModelsStepsIntoTheLastDecisionDiscounted) {
  const rl::Actor actor = untrained_actor(rl::PolicyKind::mrtl);
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  auto cross = crossroads("rollout_span", 28, 100, 'G', 'r');
  ASSERT_FALSE(::testing::Test::HasFailure());
  cross.spec.on_step = [] {
    set_crossroads_signals(libsumo::Simulation::getTime() < 36.0 ? 'G' : 'g', 'r');
    return true;
  };
  std::map<double, learn::RolloutBatch> booked;
  for (const double gamma : {0.0, 1.0}) {
    rl::RolloutCollector collector(actor, rl::RewardWeights{}, gamma, "av", 0.5, emissions, 1);
    runner.run(cross.spec, &collector);
    booked[gamma] = collector.finish();
  }
  const learn::RolloutBatch& once = booked[0.0];
  const learn::RolloutBatch& summed = booked[1.0];
  ASSERT_GT(once.step_count(), 5u);
  EXPECT_EQ(once.durations, summed.durations);
  EXPECT_EQ(once.observations, summed.observations);
  int spanning = 0;
  for (std::size_t i = 0; i < once.step_count(); ++i) {
    if (once.durations[i] == 1.0f) {
      EXPECT_EQ(once.rewards[i], summed.rewards[i]) << i;
    } else {
      ++spanning;
      EXPECT_NE(once.rewards[i], summed.rewards[i]) << i;
    }
  }
  EXPECT_GE(spanning, 1);
  fs::remove_all(cross.dir);
}

// With the trip span, an AV's last decision before its line also carries the rest of its trip:
// the same episode booked both ways has the same decisions, and only the last step of the AV's
// segment differs, lengthened by exactly the steps the driver model drove it past its line to
// the network's exit, whose rewards (cruising at 10 m/s, below zero) lower its own.
TEST(Rollout, TheTripSpanBooksTheRestOfTheTripIntoTheLastDecision) {
  const rl::Actor actor = untrained_actor(rl::PolicyKind::mrtl);
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  auto cross = crossroads("rollout_trip", 28, 100, 'G', 'r');
  ASSERT_FALSE(::testing::Test::HasFailure());
  std::map<rl::RewardSpan, learn::RolloutBatch> booked;
  std::map<rl::RewardSpan, int> past_line;  // steps that start with v past its line, on the road
  for (const rl::RewardSpan span : {rl::RewardSpan::stop_line, rl::RewardSpan::trip}) {
    cross.spec.on_step = [&past_line, span] {
      set_crossroads_signals('G', 'r');
      if (in_network("v") && libsumo::Vehicle::getNextTLS("v").empty()) ++past_line[span];
      return true;
    };
    rl::RewardWeights weights;
    weights.span = span;
    rl::RolloutCollector collector(actor, weights, 1.0, "av", 0.5, emissions, 1);
    runner.run(cross.spec, &collector);
    booked[span] = collector.finish();
  }
  const learn::RolloutBatch& line = booked[rl::RewardSpan::stop_line];
  const learn::RolloutBatch& trip = booked[rl::RewardSpan::trip];
  ASSERT_EQ(line.segments.size(), 1u);
  ASSERT_EQ(trip.segments.size(), 1u);
  EXPECT_EQ(line.segments[0].end, learn::SegmentEnd::terminal);
  EXPECT_EQ(trip.segments[0].end, learn::SegmentEnd::terminal);
  ASSERT_GT(line.step_count(), 5u);
  EXPECT_EQ(line.observations, trip.observations);
  EXPECT_EQ(line.actions, trip.actions);
  const std::size_t last = line.step_count() - 1;
  for (std::size_t i = 0; i < last; ++i) {
    EXPECT_EQ(line.durations[i], trip.durations[i]) << i;
    EXPECT_EQ(line.rewards[i], trip.rewards[i]) << i;
  }
  EXPECT_EQ(past_line[rl::RewardSpan::stop_line], past_line[rl::RewardSpan::trip]);
  EXPECT_GT(past_line[rl::RewardSpan::trip], 10);  // the 100 m beyond the junction
  EXPECT_EQ(trip.durations[last], line.durations[last] + past_line[rl::RewardSpan::trip]);
  EXPECT_LT(trip.rewards[last], line.rewards[last]);
  fs::remove_all(cross.dir);
}

// The platoon credit pools an AV's reward with the humans behind it on its lane, never with
// those ahead. Red light road, its light held green: AV v departs at 28 s, 100 m in, at the
// limit; human h either ahead of it (22 s, 100 m in, at its own 8 m/s) or behind it (32 s, from
// the start at 5 m/s, speeding up), so their rewards differ. The same episode booked with each
// credit has the same decisions: with h ahead, the platoon credit gives v exactly its own reward
// where the lane's mean does not; with h behind, the lane's mean (both are v's platoon), and
// v's own reward in the 2 s before h enters.
TEST(Rollout, ThePlatoonCreditPoolsAnAvWithTheHumansBehindIt) {
  const rl::Actor actor = untrained_actor(rl::PolicyKind::mrtl);
  auto emissions = fleet_emissions();
  sumo::EpisodeRunner runner(simulation(), emissions);
  auto road = red_light_road("rollout_platoon", "");
  ASSERT_FALSE(::testing::Test::HasFailure());
  road.spec.av_type = "av";
  road.spec.on_step = [] {
    set_crossroads_signals('G', 'G');
    return true;
  };
  for (const bool human_ahead : {true, false}) {
    std::ofstream(road.dir / "road.rou.xml")
        << "<routes><vType id=\"human\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\""
        << (human_ahead ? " maxSpeed=\"8\"/>" : "/>")
        << "<vType id=\"av\" carFollowModel=\"IDM\" length=\"5\" speedDev=\"0\"/>"
        << (human_ahead ? "<vehicle id=\"h\" type=\"human\" depart=\"22\" departSpeed=\"8\" "
                          "departPos=\"100\"><route edges=\"in out\"/></vehicle>"
                        : "")
        << "<vehicle id=\"v\" type=\"av\" depart=\"28\" departSpeed=\"10\" departPos=\"100\">"
           "<route edges=\"in out\"/></vehicle>"
        << (human_ahead ? ""
                        : "<vehicle id=\"h\" type=\"human\" depart=\"32\" departSpeed=\"5\" "
                          "departPos=\"base\"><route edges=\"in out\"/></vehicle>")
        << "</routes>\n";
    std::map<rl::RewardCredit, learn::RolloutBatch> booked;
    for (const auto credit :
         {rl::RewardCredit::ego, rl::RewardCredit::lane, rl::RewardCredit::platoon}) {
      rl::RewardWeights weights;
      weights.credit = credit;
      rl::RolloutCollector collector(actor, weights, 0.99, "av", 0.5, emissions, 1);
      runner.run(road.spec, &collector);
      booked[credit] = collector.finish();
    }
    const auto& ego = booked[rl::RewardCredit::ego];
    const auto& lane = booked[rl::RewardCredit::lane];
    const auto& platoon = booked[rl::RewardCredit::platoon];
    ASSERT_GT(ego.step_count(), 20u);
    EXPECT_EQ(ego.actions, platoon.actions);
    EXPECT_EQ(ego.actions, lane.actions);
    if (human_ahead) {
      EXPECT_EQ(platoon.rewards, ego.rewards);
      EXPECT_NE(lane.rewards, ego.rewards);
    } else {
      // Both vehicles are v's platoon.
      EXPECT_EQ(platoon.rewards, lane.rewards);
      EXPECT_NE(platoon.rewards, ego.rewards);
      for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(platoon.rewards[i], ego.rewards[i]) << i;
    }
  }
  fs::remove_all(road.dir);
}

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
