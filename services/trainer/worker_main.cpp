// eco-rollout-worker: runs the trainer's rollout tasks in this process's SUMO, on this host or
// another one (configs/dds/udp.xml), and streams the transitions back over DDS.
//
//   eco-rollout-worker --config configs/training/mrtl-p20.yaml --worker-id ID
//       [--profiles XML] [--domain N] [--health-file PATH]
//
// Exit status: 0 after SIGINT/SIGTERM, 2 for a bad argument or configuration, 1 for a failure.
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>

#include "config/yaml_section.hpp"
#include "rollout_bench.hpp"
#include "service/runtime.hpp"
#include "worker_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Rollout worker: episodes with the trainer's current policy, transitions over DDS"};
  std::string config_file, worker_id, profiles, health_file;
  int domain = -1;
  app.add_option("--config", config_file, "Training config (YAML), the trainer's")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--worker-id", worker_id, "Unique name (default: host-pid)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (overrides the config)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain (overrides the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--health-file", health_file, "Rewritten while healthy");
  bool bench = false;
  eco::trainer_service::BenchOptions bench_options;
  app.add_flag("--bench", bench, "No trainer: time episodes of the rollout path on --net/--routes");
  app.add_option("--net", bench_options.net, "Bench: SUMO network")->check(CLI::ExistingFile);
  app.add_option("--routes", bench_options.routes, "Bench: route file")->check(CLI::ExistingFile);
  app.add_option("--av-type", bench_options.av_type, "Bench: the AVs' vehicle type")
      ->capture_default_str();
  app.add_option("--policy", bench_options.policy, "Bench: a policy file (default: untrained)")
      ->check(CLI::ExistingFile);
  app.add_option("--episodes", bench_options.episodes, "Bench: episodes")
      ->check(CLI::Range(1, 1000));
  app.add_option("--horizon", bench_options.horizon_s, "Bench: measured seconds per episode")
      ->check(CLI::Range(10.0, 100000.0));
  bool exit_with_parent = false;
  app.add_flag("--exit-with-parent", exit_with_parent,
               "Stop when the process that started this one dies (a trainer's local worker)");
  CLI11_PARSE(app, argc, argv);
  if (exit_with_parent) {
    const pid_t parent = ::getppid();
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) return 0;  // the parent died before the request took effect
  }
  // A trainer passes its own command-line DDS overrides to the workers it starts.
  if (profiles.empty() && std::getenv("ECO_TRAINING_PROFILES") != nullptr) {
    profiles = std::getenv("ECO_TRAINING_PROFILES");
  }
  if (domain < 0 && std::getenv("ECO_TRAINING_DOMAIN") != nullptr) {
    domain = std::atoi(std::getenv("ECO_TRAINING_DOMAIN"));
  }
  if (worker_id.empty()) {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    worker_id = std::string(host) + "-" + std::to_string(::getpid());
  }
  eco::training::TrainingConfig config;
  try {
    config = eco::training::load_training_config(config_file);
  } catch (const std::exception& e) {
    std::cerr << "eco-rollout-worker: " << e.what() << "\n";
    return 2;
  }
  if (!profiles.empty()) config.dds.profiles = profiles;
  if (domain >= 0) config.dds.domain = domain;
  if (bench) {
    if (bench_options.net.empty() || bench_options.routes.empty()) {
      std::cerr << "eco-rollout-worker: --bench needs --net and --routes\n";
      return 2;
    }
    try {
      return eco::trainer_service::run_rollout_bench(config, bench_options);
    } catch (const std::exception& e) {
      std::cerr << "eco-rollout-worker: error: " << e.what() << "\n";
      return 1;
    }
  }
  eco::service::install_stop_handlers();
  try {
    eco::trainer_service::WorkerNode node(config, worker_id);
    node.run(health_file);
  } catch (const std::exception& e) {
    std::cerr << "eco-rollout-worker: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
