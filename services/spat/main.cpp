// eco-spat: the roadside unit broadcasting SPaT for every signalized intersection.
#include <CLI/CLI.hpp>
#include <iostream>

#include "service/runtime.hpp"
#include "spat_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SPaT broadcaster: signal phase and timing from the controllers' state"};
  std::string config_file;
  std::string health_file;
  std::string profiles;
  int domain = -1;
  app.add_option("--config", config_file, "Service config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (overrides the config)");
  app.add_option("--domain", domain, "DDS domain (overrides the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--health-file", health_file, "Rewritten every second while healthy");
  CLI11_PARSE(app, argc, argv);
  try {
    auto config = eco::spat_service::load_spat_config(config_file);
    if (!profiles.empty()) config.dds.profiles = profiles;
    if (domain >= 0) config.dds.domain = domain;
    eco::service::install_stop_handlers();
    eco::spat_service::SpatNode node(config);
    node.run(health_file);
  } catch (const std::exception& e) {
    std::cerr << "eco-spat: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
