#pragma once
// Evaluates catalog scenarios in this process: one SUMO simulation reloaded per episode, the
// method's controller on the AVs, NeuralMOVES on every counted trip. eco-eval's worker processes
// each hold one of these (libsumo allows one simulation per process).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "emissions/fleet_emissions.hpp"
#include "eval/eval_config.hpp"
#include "eval/result_row.hpp"
#include "scenario/suite.hpp"
#include "sumo/simulation.hpp"

namespace eco::eval {

// The methods eco-eval knows; "idm" leaves every vehicle to SUMO's IDM.
const std::vector<std::string>& available_methods();
// Throws std::invalid_argument listing the available methods.
void check_method(const std::string& method);

class ScenarioEvaluator {
 public:
  ScenarioEvaluator(const EvalConfig& config, const std::filesystem::path& catalog_file,
                    std::string method);
  ~ScenarioEvaluator();

  // Seed 0 uses the catalog's route file; other seeds regenerate the demand from the suite saved
  // beside the catalog, into a temporary file removed afterwards.
  EvalRow evaluate(const scenario::ScenarioEntry& entry, int seed);

 private:
  std::filesystem::path route_file_for(const scenario::ScenarioEntry& entry, int seed);

  EvalConfig config_;
  std::filesystem::path catalog_dir_;
  std::string method_;
  std::optional<scenario::SuiteConfig> suite_;
  std::filesystem::path scratch_dir_;
  emissions::FleetEmissions emissions_;
  sumo::Simulation simulation_;
};

}  // namespace eco::eval
