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
#include "rl/actor.hpp"
#include "scenario/suite.hpp"
#include "sumo/simulation.hpp"

namespace eco::eval {

// The methods eco-eval knows; "idm" leaves every vehicle to SUMO's IDM; "mrtl" and "mtl" drive
// the AVs with a trained policy file.
const std::vector<std::string>& available_methods();
bool is_learned_method(const std::string& method);
// Throws std::invalid_argument listing the available methods.
void check_method(const std::string& method);

class ScenarioEvaluator {
 public:
  // `policy_file`: the trained policy of the learned methods (mrtl, mtl), refused if its kind
  // differs from the method's.
  ScenarioEvaluator(const EvalConfig& config, const std::filesystem::path& catalog_file,
                    std::string method, const std::filesystem::path& policy_file = {});
  ~ScenarioEvaluator();

  // Seed 0 uses the catalog's route file; other seeds regenerate the demand from the suite saved
  // beside the catalog, into a temporary file removed afterwards.
  EvalRow evaluate(const scenario::ScenarioEntry& entry, int seed);

  // From now on every episode also keeps SUMO's own outputs (see EpisodeSpec::sumo_output_dir)
  // in `root`/<scenario_id>-s<seed>/.
  void keep_sumo_outputs(const std::filesystem::path& root) { sumo_output_root_ = root; }

 private:
  std::filesystem::path route_file_for(const scenario::ScenarioEntry& entry, int seed);

  EvalConfig config_;
  std::filesystem::path catalog_dir_;
  std::string method_;
  std::optional<rl::Actor> actor_;
  std::uint32_t policy_version_ = 0;
  std::optional<scenario::SuiteConfig> suite_;
  std::filesystem::path scratch_dir_;
  std::filesystem::path sumo_output_root_;
  emissions::FleetEmissions emissions_;
  sumo::Simulation simulation_;
};

}  // namespace eco::eval
