// eco-trainer: MRTL / MTL training with PPO over rollout workers on DDS.
//
//   eco-trainer --config configs/training/mrtl-p20.yaml --catalog out/scenarios/paper/catalog.csv
//       [--out DIR] [--resume] [--local-workers N] [--iterations N] [--stop-after N]
//       [--profiles XML] [--domain N] [--health-file PATH]
//
// Exit status: 0 when training completed (or --stop-after was reached), 1 when stopped by a
// signal or failed, 2 for a bad argument or configuration.
#include <CLI/CLI.hpp>
#include <iostream>

#include "common/process.hpp"
#include "config/yaml_section.hpp"
#include "service/runtime.hpp"
#include "trainer_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"MRTL / MTL trainer: PPO updates from rollout workers over DDS, versioned policies"};
  std::string config_file, catalog, out, profiles, health_file;
  bool resume = false;
  int local_workers = -1, iterations = -1, stop_after = -1, domain = -1;
  app.add_option("--config", config_file, "Training config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--catalog", catalog, "Scenario catalog of the suite (eco-scenarios generate)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "Output folder (default out/training/<run_id>)");
  app.add_flag("--resume", resume, "Continue from the newest checkpoint in the output folder");
  app.add_option("--local-workers", local_workers,
                 "Rollout workers to start here (config: workers.local)")
      ->check(CLI::Range(0, 256));
  app.add_option("--iterations", iterations, "Total iterations (overrides the config)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--stop-after", stop_after, "Stop after this many iterations of this process")
      ->check(CLI::Range(0, 100000));
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (overrides the config)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain (overrides the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--health-file", health_file, "Rewritten while healthy");
  CLI11_PARSE(app, argc, argv);

  eco::training::TrainingConfig config;
  try {
    config = eco::training::load_training_config(config_file);
  } catch (const std::exception& e) {
    std::cerr << "eco-trainer: " << e.what() << "\n";
    return 2;
  }
  if (iterations > 0) config.iterations = iterations;
  if (!profiles.empty()) config.dds.profiles = profiles;
  if (domain >= 0) config.dds.domain = domain;
  eco::trainer_service::TrainerOptions options;
  options.catalog = catalog;
  options.out_dir = out.empty() ? std::filesystem::path("out/training") / config.run_id
                                : std::filesystem::path(out);
  options.resume = resume;
  options.local_workers = local_workers >= 0 ? local_workers : config.workers.local;
  options.worker_executable = eco::self_executable().parent_path() / "eco-rollout-worker";
  options.config_file = std::filesystem::absolute(config_file);
  options.stop_after = stop_after;
  // Local workers follow the command line's DDS overrides too.
  if (!profiles.empty() || domain >= 0) {
    if (!profiles.empty())
      setenv("ECO_TRAINING_PROFILES", std::filesystem::absolute(profiles).c_str(), 1);
    if (domain >= 0) setenv("ECO_TRAINING_DOMAIN", std::to_string(domain).c_str(), 1);
  }
  eco::service::install_stop_handlers();
  try {
    eco::trainer_service::TrainerNode node(std::move(config), std::move(options));
    return node.run(health_file);
  } catch (const eco::config::ConfigError& e) {
    std::cerr << "eco-trainer: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "eco-trainer: error: " << e.what() << "\n";
    return 1;
  }
}
