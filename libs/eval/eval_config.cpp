#include "eval/eval_config.hpp"

#include "config/yaml_section.hpp"

namespace eco::eval {

EvalConfig load_eval_config(const std::filesystem::path& file) {
  const config::Section root = config::load_file(file);
  EvalConfig c;
  c.source = file;
  const config::Section episode = root.section("episode");
  c.timing.step_s = episode.number_or("step_s", {0.05, 2.0}, c.timing.step_s);
  c.timing.warmup_s = episode.number_or("warmup_s", {0.0, 3600.0}, c.timing.warmup_s);
  c.timing.horizon_s = episode.number_or("horizon_s", {1.0, 86400.0}, c.timing.horizon_s);
  episode.reject_unknown_keys();
  const config::Section emissions = root.section("emissions");
  const std::filesystem::path fleet = emissions.text("fleet");
  c.fleet_config =
      fleet.is_absolute() ? fleet : std::filesystem::absolute(file).parent_path() / fleet;
  if (!std::filesystem::exists(c.fleet_config)) {
    throw emissions.error("fleet", "file " + c.fleet_config.string() + " does not exist");
  }
  emissions.reject_unknown_keys();
  const config::Section nominal = root.section_or_empty("nominal");
  control::NominalParams& n = c.nominal;
  n.step_s = c.timing.step_s;
  n.max_accel_m_s2 = nominal.number_or("max_accel_m_s2", {0.1, 10}, n.max_accel_m_s2);
  n.max_decel_m_s2 = nominal.number_or("max_decel_m_s2", {0.1, 15}, n.max_decel_m_s2);
  n.min_speed_m_s = nominal.number_or("min_speed_m_s", {0, 5}, n.min_speed_m_s);
  const config::Section idm = nominal.section_or_empty("idm");
  n.idm.max_accel_m_s2 = idm.number_or("accel_m_s2", {0.1, 10}, n.idm.max_accel_m_s2);
  n.idm.comfort_decel_m_s2 = idm.number_or("decel_m_s2", {0.1, 15}, n.idm.comfort_decel_m_s2);
  n.idm.time_headway_s = idm.number_or("tau_s", {0.1, 5}, n.idm.time_headway_s);
  n.idm.min_gap_m = idm.number_or("min_gap_m", {0, 20}, n.idm.min_gap_m);
  n.idm.delta = idm.number_or("delta", {1, 10}, n.idm.delta);
  idm.reject_unknown_keys();
  nominal.reject_unknown_keys();
  root.reject_unknown_keys();
  return c;
}

}  // namespace eco::eval
