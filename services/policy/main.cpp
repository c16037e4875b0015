// eco-policy: the per-vehicle (or pooled) driving policy of the AVs.
#include <CLI/CLI.hpp>
#include <iostream>

#include "eval/eval_config.hpp"
#include "policy_node.hpp"
#include "service/runtime.hpp"

int main(int argc, char** argv) {
  CLI::App app{"AV policy: perception + SPaT in, one acceleration command per AV per tick out"};
  std::string config_file;
  std::string health_file;
  std::string profiles;
  std::string method;
  std::string evaluation;
  int domain = -1;
  int spat_wait_ms = -1;
  std::vector<std::string> only;
  std::vector<std::string> exclude;
  app.add_option("--config", config_file, "Service config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--vehicle", only, "Serve only this AV (repeatable): an on-board unit");
  app.add_option("--exclude", exclude, "Serve every AV but this one (repeatable)");
  app.add_option("--method", method, "nominal | idm | mrtl | mtl (overrides the config)")
      ->check(CLI::IsMember({"nominal", "idm", "mrtl", "mtl"}));
  std::string policy_file, follow_run;
  app.add_option("--policy", policy_file, "Trained policy file (mrtl, mtl; overrides the config)")
      ->check(CLI::ExistingFile);
  app.add_option("--follow-run", follow_run,
                 "Hot-swap to each new version this training run publishes");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (overrides the config)");
  app.add_option("--domain", domain, "DDS domain (overrides the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--evaluation", evaluation,
                 "Take the nominal parameters and step of this evaluation config")
      ->check(CLI::ExistingFile);
  app.add_option("--spat-wait-ms", spat_wait_ms,
                 "Wait this long for a tick's SPaT before using the newest held")
      ->check(CLI::Range(0, 600000));
  app.add_option("--health-file", health_file, "Rewritten every second while healthy");
  CLI11_PARSE(app, argc, argv);
  try {
    auto config = eco::policy_service::load_policy_config(config_file);
    if (!profiles.empty()) config.dds.profiles = profiles;
    if (domain >= 0) config.dds.domain = domain;
    if (!method.empty()) config.method = method;
    if (!policy_file.empty()) config.policy_file = policy_file;
    if (!follow_run.empty()) config.follow_run = follow_run;
    if (spat_wait_ms >= 0) config.spat_wait_ms = spat_wait_ms;
    if (!evaluation.empty()) config.nominal = eco::eval::load_eval_config(evaluation).nominal;
    eco::policy_service::VehicleFilter filter{{only.begin(), only.end()},
                                              {exclude.begin(), exclude.end()}};
    eco::service::install_stop_handlers();
    eco::policy_service::PolicyNode node(config, std::move(filter));
    node.run(health_file);
  } catch (const std::exception& e) {
    std::cerr << "eco-policy: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
