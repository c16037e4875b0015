// eco-scenarios: generates the procedurally built suite of intersection approaches.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "config/yaml_section.hpp"
#include "scenario/generator.hpp"
#include "scenario/suite.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate a scenario suite: SUMO networks, routes and catalog.csv"};
  app.require_subcommand(1);
  CLI::App* generate = app.add_subcommand("generate", "Build every approach of a suite");
  std::string suite_file;
  eco::scenario::GenerateOptions options;
  std::string out_dir;
  bool quiet = false;
  generate
      ->add_option("--suite", suite_file, "Suite file (YAML), e.g. configs/scenarios/paper.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  generate->add_option("--out", out_dir, "Output folder (catalog.csv and one folder per approach)")
      ->required();
  generate->add_option("--limit", options.limit, "Only the first N approaches of the suite")
      ->check(CLI::Range(1, 100000));
  generate->add_option("--jobs", options.jobs, "Approaches built in parallel")
      ->check(CLI::Range(1, 256));
  generate->add_flag("--quiet", quiet, "No progress bar");
  CLI11_PARSE(app, argc, argv);

  options.out_dir = out_dir;
  options.progress = !quiet;
  try {
    const auto start = std::chrono::steady_clock::now();
    const auto suite = eco::scenario::load_suite(suite_file);
    const auto report = eco::scenario::generate_suite(suite, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("suite %s: %zu scenarios from %d approaches (%d built, %d up to date) in %.1f s\n",
                suite.name.c_str(), report.scenarios.size(),
                report.approaches_built + report.approaches_up_to_date, report.approaches_built,
                report.approaches_up_to_date, seconds);
    std::printf("catalog: %s\n", (options.out_dir / "catalog.csv").c_str());
  } catch (const std::exception& e) {
    std::cerr << "eco-scenarios: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
