// eco-simulator: one SUMO episode in lockstep with the deployed policy services over DDS.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>

#include "common/csv.hpp"
#include "common/files.hpp"
#include "dds/topics.hpp"
#include "emissions/fleet_emissions.hpp"
#include "eval/result_row.hpp"
#include "idl/simPubSubTypes.h"
#include "scenario/catalog.hpp"
#include "service/runtime.hpp"
#include "simulator_node.hpp"
#include "sumo/simulation.hpp"

namespace {

struct Request {
  std::string config;
  std::string catalog;
  std::string scenario;
  std::string net;
  std::string routes;
  std::string approach_edge;
  std::string out;
  std::string method_label = "dds";
  std::string profiles;
  std::string health_file;
  std::string evaluation;
  std::string av_type;
  int domain = -1;
  int policies = 1;
  int monitors = 0;
  int deadline_ms = -1;
  int seed = 0;
  double realtime = -1.0;  // from the config unless given
  bool gui = false;
};

eco::scenario::ScenarioEntry resolve(const Request& r,
                                     const eco::simulator::SimulatorConfig& config) {
  if (r.net.empty()) {
    const std::string catalog = r.catalog.empty() ? config.default_catalog.string() : r.catalog;
    const std::string id = r.scenario.empty() ? config.default_scenario : r.scenario;
    if (catalog.empty() || id.empty()) {
      throw std::runtime_error("no scenario: give --catalog and --scenario, or --net and --routes");
    }
    if (!std::filesystem::exists(catalog)) {
      throw std::runtime_error(catalog + ": no such catalog (generate it with eco-scenarios)");
    }
    for (auto& e : eco::scenario::read_catalog(catalog)) {
      if (e.scenario_id == id) return e;
    }
    throw std::runtime_error("scenario '" + id + "' is not in " + catalog);
  }
  eco::scenario::ScenarioEntry e;
  e.scenario_id = std::filesystem::path(r.net).stem().string();
  e.net_file = r.net;
  e.route_file = r.routes;
  e.approach_edge = r.approach_edge;
  e.demand_duration_s = 1e12;
  for (const auto& f : {e.net_file, e.route_file}) {
    if (!std::filesystem::exists(f)) throw std::runtime_error(f.string() + ": cannot be read");
  }
  return e;
}

int run(const Request& r) {
  auto config = eco::simulator::load_simulator_config(r.config);
  if (!r.profiles.empty()) config.dds.profiles = r.profiles;
  if (r.domain >= 0) config.dds.domain = r.domain;
  if (!r.av_type.empty()) config.av_type = r.av_type;
  config.expected_policies = r.policies;
  config.expected_monitors = r.monitors;
  if (r.deadline_ms > 0) config.deadline_ms = r.deadline_ms;
  if (!r.evaluation.empty()) config.evaluation = eco::eval::load_eval_config(r.evaluation);
  if (r.realtime >= 0.0) config.realtime_factor = r.realtime;
  const auto entry = resolve(r, config);
  const auto& timing = config.evaluation.timing;
  if (timing.warmup_s + timing.horizon_s > entry.demand_duration_s + 1e-9) {
    throw std::runtime_error(entry.scenario_id +
                             ": warm-up + horizon exceed the scenario's demand");
  }

  eco::sumo::Simulation simulation(r.gui ? eco::sumo::Backend::gui
                                         : eco::sumo::Backend::in_process);
  eco::service::install_stop_handlers();
  eco::service::HealthFile health(r.health_file);
  health.beat("starting");
  eco::dds::Participant participant(config.dds);
  eco::dds::Writer<eco_msgs::sim::EpisodeEvent, eco_msgs::sim::EpisodeEventPubSubType> events(
      participant, eco::dds::topics::kEpisode);
  const std::string episode_id =
      entry.scenario_id + "-s" + std::to_string(r.seed) + "-" +
      std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  eco::simulator::DdsLockstep lockstep(config, participant, episode_id);
  lockstep.wait_for_peers();

  auto emissions = eco::emissions::FleetEmissions::from_config(config.evaluation.fleet_config);
  eco::sumo::EpisodeRunner runner(simulation, emissions);
  eco::sumo::EpisodeSpec spec;
  spec.net_file = entry.net_file;
  spec.route_file = entry.route_file;
  spec.approach_edge = entry.approach_edge;
  spec.seed = r.seed;
  eco::eval::apply_episode_settings(config.evaluation, spec);
  spec.av_type = config.av_type;
  const auto announce = [&](eco_msgs::sim::EpisodeEventKind kind, const std::string& detail = "",
                            const std::optional<eco::simulator::DdsLockstep::ClockTick>& last =
                                std::nullopt) {
    eco_msgs::sim::EpisodeEvent e;
    if (last) {
      e.tick(last->tick);
      e.time_s(last->time_s);
    }
    e.episode_id(episode_id);
    e.kind(kind);
    e.scenario_id(entry.scenario_id);
    e.seed(r.seed);
    e.commands_applied(lockstep.counts().applied);
    e.commands_missed(lockstep.counts().missed);
    e.detail(detail);
    events.write(e);
  };
  announce(eco_msgs::sim::EPISODE_STARTED);
  spec.on_step = [&] {
    health.beat("running");
    return !eco::service::stop_requested();
  };
  const auto result = runner.run(spec, &lockstep);
  const auto& counts = lockstep.counts();
  const bool stopped = eco::service::stop_requested();
  announce(stopped ? eco_msgs::sim::EPISODE_ABORTED : eco_msgs::sim::EPISODE_FINISHED,
           stopped ? "stopped by signal" : "", lockstep.last_clock());
  // The monitors hear the episode's last ticks and its end before this process, which repairs
  // their lost samples, is gone. One budget for both waits.
  constexpr std::chrono::milliseconds kDeliveryTimeout{2000};
  const auto until = std::chrono::steady_clock::now() + kDeliveryTimeout;
  if (!lockstep.wait_delivered(until) || !events.wait_acknowledged(until)) {
    std::cerr
        << "eco-simulator: the monitors had not acknowledged the episode's last samples after "
        << kDeliveryTimeout.count() << " ms\n";
  }
  std::cout << "episode " << episode_id << ": " << result.steps << " steps, commands applied "
            << counts.applied << ", missed " << counts.missed << ", invalid " << counts.invalid
            << ", duplicated " << counts.duplicated << ", stale SPaT " << counts.stale_spat
            << ", ticks resent " << counts.resent << ", co2 " << result.metrics.co2_g_per_veh
            << " g/veh, collisions " << result.collisions << "\n";
  if (!r.out.empty()) {
    const eco::eval::EvalRow row{entry, r.method_label, r.seed, result};
    eco::write_file_atomically(
        r.out, eco::csv::join_row(eco::eval::result_columns()) +
                   ",commands_applied,commands_missed,commands_invalid,commands_duplicated,"
                   "commands_stale_spat\n" +
                   eco::csv::join_row(eco::eval::result_fields(row)) + "," +
                   std::to_string(counts.applied) + "," + std::to_string(counts.missed) + "," +
                   std::to_string(counts.invalid) + "," + std::to_string(counts.duplicated) + "," +
                   std::to_string(counts.stale_spat) + "\n");
  }
  return stopped ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulator service: one SUMO episode in lockstep with the policies over DDS"};
  Request r;
  app.add_option("--config", r.config, "Service config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* catalog = app.add_option("--catalog", r.catalog, "catalog.csv of a generated suite")
                      ->check(CLI::ExistingFile);
  app.add_option("--scenario", r.scenario, "Scenario id in the catalog (default: the config's)");
  auto* net =
      app.add_option("--net", r.net, "A SUMO network with traffic lights")->excludes(catalog);
  app.add_option("--routes", r.routes, "Route file for --net")->needs(net);
  app.add_option("--approach-edge", r.approach_edge,
                 "With --net: the edge whose vehicles are measured (default: every vehicle)");
  app.add_option("--seed", r.seed, "Episode seed (SUMO's)")->check(CLI::Range(0, 1000000));
  app.add_option("--out", r.out, "Write the episode's result row (CSV)");
  app.add_option("--method-label", r.method_label, "Method name written in the result row");
  app.add_option("--realtime", r.realtime,
                 "Pace to this many times real time (0: as fast as possible)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_flag("--gui", r.gui,
               "Show the simulation in sumo-gui (needs an X display; driven over TraCI, so "
               "slower: pair it with --realtime 1 to watch)");
  app.add_option("--profiles", r.profiles, "Fast DDS XML profiles (overrides the config)");
  app.add_option("--domain", r.domain, "DDS domain (overrides the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--policies", r.policies,
                 "Policy processes to wait for (up to wait_for_policy_s) before the first tick")
      ->check(CLI::Range(0, 10000));
  app.add_option("--monitors", r.monitors,
                 "Emission monitors to wait for (up to wait_for_policy_s) before the first tick")
      ->check(CLI::Range(0, 10000));
  app.add_option("--deadline-ms", r.deadline_ms, "How long a tick waits for its commands")
      ->check(CLI::Range(1, 600000));
  app.add_option("--av-type", r.av_type, "SUMO vehicle type of the AVs (default: av)");
  app.add_option("--evaluation", r.evaluation, "Evaluation config (overrides the config's)")
      ->check(CLI::ExistingFile);
  app.add_option("--health-file", r.health_file, "Rewritten every second while healthy");
  CLI11_PARSE(app, argc, argv);
  if (!r.net.empty() && r.routes.empty()) {
    std::cerr << "eco-simulator: error: --net needs --routes\n";
    return 2;
  }
  try {
    return run(r);
  } catch (const std::exception& e) {
    std::cerr << "eco-simulator: error: " << e.what() << "\n";
    return 2;
  }
}
