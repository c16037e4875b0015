// Episodes through real SUMO: the generated signal program as SUMO runs it, and a one-vehicle
// trip whose metrics can be worked out by hand.
#include "sumo/episode.hpp"

#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <filesystem>
#include <fstream>

#include "common/process.hpp"
#include "emissions/fleet_emissions.hpp"
#include "emissions/model_location.hpp"
#include "scenario/catalog.hpp"
#include "scenario/generator.hpp"
#include "scenario/suite.hpp"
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

}  // namespace
}  // namespace eco
