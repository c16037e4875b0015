#include "eval/eval_config.hpp"

#include "config/yaml_section.hpp"
#include "control/nominal_config.hpp"

namespace eco::eval {

EvalConfig load_eval_config(const std::filesystem::path& file,
                            const std::vector<std::string>& overrides) {
  const config::Section root = config::load_file(file, overrides);
  EvalConfig c;
  c.source = file;
  const config::Section episode = root.section("episode");
  c.timing.step_s = episode.number_or("step_s", {0.05, 2.0}, c.timing.step_s);
  c.timing.warmup_s = episode.number_or("warmup_s", {0.0, 3600.0}, c.timing.warmup_s);
  c.timing.horizon_s = episode.number_or("horizon_s", {1.0, 86400.0}, c.timing.horizon_s);
  c.permissive_stop_bound = episode.boolean_or("permissive_stop_bound", c.permissive_stop_bound);
  c.approach_green =
      episode.choice_or("signals", {"planned", "approach_green"}, "planned") == "approach_green";
  episode.reject_unknown_keys();
  const config::Section emissions = root.section("emissions");
  const std::filesystem::path fleet = emissions.text("fleet");
  c.fleet_config =
      fleet.is_absolute() ? fleet : std::filesystem::absolute(file).parent_path() / fleet;
  if (!std::filesystem::exists(c.fleet_config)) {
    throw emissions.error("fleet", "file " + c.fleet_config.string() + " does not exist");
  }
  emissions.reject_unknown_keys();
  c.nominal = control::read_nominal_params(root.section_or_empty("nominal"), c.timing.step_s);
  c.control_noise = control::read_control_noise(root.section_or_empty("control_noise"));
  c.spat_impairments = spat::read_impairments(root.section_or_empty("spat_impairments"));
  const config::Section safety = root.section_or_empty("safety");
  c.emergency_decel_m_s2 =
      safety.number_or("emergency_decel_m_s2", {0.1, 20.0}, c.emergency_decel_m_s2);
  const config::Section following = safety.section_or_empty("safe_following");
  control::SafeFollowing& f = c.nominal.safe_following;
  f.reaction_s = following.number_or("reaction_s", {0.0, 5.0}, f.reaction_s);
  f.decel_m_s2 = following.number_or("decel_m_s2", {0.5, 15.0}, f.decel_m_s2);
  f.max_decel_m_s2 = following.number_or("max_decel_m_s2", {f.decel_m_s2, 20.0}, f.max_decel_m_s2);
  f.min_gap_m = following.number_or("min_gap_m", {0.0, 20.0}, f.min_gap_m);
  following.reject_unknown_keys();
  safety.reject_unknown_keys();
  root.reject_unknown_keys();
  return c;
}

void apply_episode_settings(const EvalConfig& config, sumo::EpisodeSpec& spec) {
  spec.timing = config.timing;
  spec.permissive_stop_bound = config.permissive_stop_bound;
  spec.approach_green = config.approach_green;
  spec.emergency_decel_m_s2 = config.emergency_decel_m_s2;
}

}  // namespace eco::eval
