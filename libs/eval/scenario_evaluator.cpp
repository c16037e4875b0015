#include "eval/scenario_evaluator.hpp"

#include <unistd.h>

#include <stdexcept>

#include "common/files.hpp"
#include "common/rng.hpp"
#include "scenario/intersection.hpp"
#include "scenario/routes.hpp"
#include "sumo/policy_controller.hpp"

namespace eco::eval {

const std::vector<std::string>& available_methods() {
  static const std::vector<std::string> methods = {"idm", "nominal", "mrtl", "mtl"};
  return methods;
}

bool is_learned_method(const std::string& method) { return method == "mrtl" || method == "mtl"; }

void check_method(const std::string& method) {
  for (const auto& m : available_methods()) {
    if (m == method) return;
  }
  std::string known;
  for (const auto& m : available_methods()) known += (known.empty() ? "" : ", ") + m;
  throw std::invalid_argument("method '" + method + "' is not available; available: " + known);
}

ScenarioEvaluator::ScenarioEvaluator(const EvalConfig& config,
                                     const std::filesystem::path& catalog_file, std::string method,
                                     const std::filesystem::path& policy_file)
    : config_(config),
      catalog_dir_(std::filesystem::absolute(catalog_file).parent_path()),
      method_(std::move(method)),
      emissions_(emissions::FleetEmissions::from_config(config.fleet_config)) {
  check_method(method_);
  if (is_learned_method(method_)) {
    if (policy_file.empty())
      throw std::invalid_argument("method " + method_ + " needs a policy file");
    const learn::PolicyBundle bundle = learn::load_policy_file(policy_file);
    if (bundle.kind != method_) {
      throw std::invalid_argument(policy_file.string() + " holds a " + bundle.kind +
                                  " policy, not " + method_);
    }
    actor_.emplace(rl::Actor::from_bundle(bundle, config_.nominal));
    policy_version_ = static_cast<std::uint32_t>(bundle.policy_version);
  }
}

ScenarioEvaluator::~ScenarioEvaluator() {
  if (!scratch_dir_.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(scratch_dir_, ignored);
  }
}

std::filesystem::path ScenarioEvaluator::route_file_for(const scenario::ScenarioEntry& entry,
                                                        int seed) {
  if (seed == 0) return entry.route_file;
  if (!suite_) suite_ = scenario::load_suite(catalog_dir_ / "suite.yaml");
  if (scratch_dir_.empty()) {
    std::string pattern = (std::filesystem::temp_directory_path() / "eco-eval-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder for per-seed routes");
    }
    scratch_dir_ = pattern;
  }
  const auto intersection = scenario::design_intersection(entry.context, *suite_);
  const auto file = scratch_dir_ / (entry.scenario_id + "-s" + std::to_string(seed) + ".rou.xml");
  write_file_atomically(
      file, scenario::routes_xml(entry.context, intersection, *suite_, entry.penetration, seed));
  return file;
}

EvalRow ScenarioEvaluator::evaluate(const scenario::ScenarioEntry& entry, int seed) {
  const auto& t = config_.timing;
  if (t.warmup_s + t.horizon_s > entry.demand_duration_s + 1e-9) {
    throw std::runtime_error(entry.scenario_id + ": warm-up + horizon (" +
                             std::to_string(t.warmup_s + t.horizon_s) +
                             " s) exceed the demand the suite generated (" +
                             std::to_string(entry.demand_duration_s) + " s)");
  }
  sumo::EpisodeSpec spec;
  spec.net_file = entry.net_file;
  spec.route_file = route_file_for(entry, seed);
  spec.approach_edge = entry.approach_edge;
  spec.seed = seed;
  apply_episode_settings(config_, spec);
  spec.av_type = scenario::kAvType;
  if (!sumo_output_root_.empty()) {
    spec.sumo_output_dir = sumo_output_root_ / (entry.scenario_id + "-s" + std::to_string(seed));
    std::filesystem::create_directories(spec.sumo_output_dir);
  }
  sumo::EpisodeRunner runner(simulation_, emissions_);
  std::unique_ptr<control::Policy> policy;
  if (method_ == "nominal") policy = std::make_unique<control::NominalPolicy>(config_.nominal);
  if (actor_) policy = std::make_unique<rl::LearnedPolicy>(*actor_, policy_version_);
  std::optional<sumo::PolicyController> controller;
  if (policy) {
    // Impairments get streams of their own per scenario and episode seed.
    std::optional<control::ControlNoise> noise;
    if (config_.control_noise.active()) {
      noise.emplace(config_.control_noise, entry.scenario_id, static_cast<std::uint64_t>(seed));
    }
    std::optional<spat::ImpairedReceiver> spat_link;
    if (config_.spat_impairments.active()) {
      spat::Impairments imp = config_.spat_impairments;
      imp.seed = derive_seed(imp.seed, entry.scenario_id, static_cast<std::uint64_t>(seed));
      spat_link.emplace(imp);
    }
    controller.emplace(*policy, scenario::kAvType, t.step_s, config_.nominal.safe_following,
                       std::move(noise), std::move(spat_link));
  }
  EvalRow row{entry, method_, seed, runner.run(spec, controller ? &*controller : nullptr)};
  if (seed != 0) std::filesystem::remove(spec.route_file);
  return row;
}

}  // namespace eco::eval
